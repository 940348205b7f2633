// formica.controllers(), engines(), layouts(), world_keys(), load_plugin(), register_controller().
#include <pybind11/stl.h>

#include "core/plugin_loader.h"
#include "core/settings.h"
#include "core/world_spec.h"
#include "python/module.h"
#include "python/py_controller.h"

namespace formica::python {

namespace {

py::dict KeyDict(const KeyDoc& k, const std::string& owner) {
  py::dict d;
  d["owner"] = owner;
  d["name"] = k.name;
  d["type"] = k.type;
  d["unit"] = k.unit;
  d["default"] = k.fallback;
  d["description"] = k.description;
  return d;
}

py::list Keys(const std::vector<KeyDoc>& keys, const std::string& owner) {
  py::list out;
  for (const KeyDoc& k : keys) out.append(KeyDict(k, owner));
  return out;
}

py::dict Parameter(const ParameterSpec& p) {
  py::dict d;
  d["name"] = p.name;
  d["symbol"] = p.symbol;
  d["unit"] = p.unit;
  d["description"] = p.description;
  d["initial"] = p.initial.ToString();
  if (p.initial.kind == InitialDistribution::Kind::kUniform) {
    d["initial_range"] = py::make_tuple(p.initial.a, p.initial.b);
  } else {
    d["initial_rate"] = p.initial.a;
  }
  return d;
}

py::list Controllers() {
  const Registry& r = TheRegistry();
  py::list out;
  for (const auto& c : r.controllers()) {
    py::dict d;
    d["id"] = c->id();
    d["description"] = c->description();
    d["origin"] = r.Origin(c.get());
    py::list params, settings;
    for (const ParameterSpec& p : c->parameters()) params.append(Parameter(p));
    for (const SettingSpec& s : c->settings()) {
      py::dict sd;
      sd["name"] = s.name;
      sd["type"] = s.type;
      sd["unit"] = s.unit;
      sd["default"] = s.fallback;
      sd["description"] = s.description;
      sd["min"] = s.min;
      sd["max"] = s.max;
      settings.append(sd);
    }
    d["parameters"] = params;
    d["settings"] = settings;
    out.append(d);
  }
  return out;
}

template <typename T>
py::list Keyed(const std::vector<std::unique_ptr<T>>& entries, const char* kind) {
  const Registry& r = TheRegistry();
  py::list out;
  for (const auto& e : entries) {
    py::dict d;
    d["id"] = e->id();
    d["description"] = e->description();
    d["origin"] = r.Origin(e.get());
    d["keys"] = Keys(e->keys(), std::string(kind) + " " + e->id());
    out.append(d);
  }
  return out;
}

py::list WorldKeyList() {
  const Registry& r = TheRegistry();
  py::list out = Keys(WorldKeys(&r), "world");
  for (const auto& e : r.engines()) {
    for (const KeyDoc& k : e->keys()) out.append(KeyDict(k, "engine " + e->id()));
  }
  for (const auto& l : r.layouts()) {
    for (const KeyDoc& k : l->keys()) out.append(KeyDict(k, "layout " + l->id()));
  }
  return out;
}

py::list Libraries() {
  py::list out;
  for (const LoadedPlugin& p : TheRegistry().plugins()) {
    py::dict d;
    d["name"] = p.name;
    d["path"] = p.path;
    d["hash"] = p.hash;
    out.append(d);
  }
  return out;
}

// A class registered again under its id takes the first's place (same parameters only);
// an id that a C++ plug-in holds is refused by the registry, naming where it came from.
std::string RegisterController(py::object cls) {
  auto plugin = std::make_unique<PyControllerPlugin>(std::move(cls));
  Registry& r = TheRegistry();
  if (const ControllerPlugin* old = r.FindController(plugin->id())) {
    if (auto* same_kind = dynamic_cast<PyControllerPlugin*>(const_cast<ControllerPlugin*>(old))) {
      same_kind->Replace(std::move(*plugin));
      r.SetOrigin(same_kind, same_kind->origin());
      return same_kind->id();
    }
  }
  const std::string id = plugin->id();
  const std::string saved = r.origin();
  r.set_origin(plugin->origin());
  try {
    r.Add(std::move(plugin));
  } catch (...) {
    r.set_origin(saved);
    throw;
  }
  r.set_origin(saved);
  return id;
}

}  // namespace

void BindRegistry(py::module_& m) {
  m.def("controllers", &Controllers, "the registered controllers: id, description, origin, parameters, settings");
  m.def("engines", [] { return Keyed(TheRegistry().engines(), "engine"); }, "the engines, with the keys of their sections");
  m.def("layouts", [] { return Keyed(TheRegistry().layouts(), "layout"); }, "the layouts, with their keys under layout:");
  m.def("world_keys", &WorldKeyList, "every world-file key: the world's own, each engine's and each layout's");
  m.def("libraries", &Libraries, "the plug-in libraries loaded");
  m.def("load_plugin", [](const std::string& path) { return LoadPlugin(path, TheRegistry()); }, py::arg("path"),
        "loads a plug-in library (its code runs in this process); returns the name it gives");
  m.def("_register_controller", &RegisterController, py::arg("cls"));
}

}  // namespace formica::python
