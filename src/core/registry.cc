#include "core/registry.h"

#include <cctype>
#include <cmath>
#include <set>

#include "core/error.h"

namespace formica {

namespace {
template <typename T>
std::size_t IndexOf(const std::vector<std::unique_ptr<T>>& v, const std::string& id) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i]->id() == id) return i;
  }
  return v.size();
}

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

// A name written into YAML and CSV as it is: letters, digits, '_' (and '.', '-' in ids).
bool PlainName(const std::string& s, bool id) {
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '_' || (id && (c == '.' || c == '-'))) continue;
    return false;
  }
  return true;
}

// The refusal of `id` when it is already registered by `first` (an origin).
ConfigError Duplicate(const std::string& origin, const char* what, const std::string& id, const std::string& first) {
  return ConfigError(origin, "", std::string(what) + " id '" + id + "'" + " is already registered (by " + first + ")");
}

template <typename T>
void AddUnique(std::vector<std::unique_ptr<T>>& v, std::vector<std::string>& origins, std::unique_ptr<T> p,
               const std::string& origin, const char* what) {
  FORMICA_THROW_UNLESS(p != nullptr, what);
  const std::string id = p->id();
  if (id.empty()) throw ConfigError(origin, "", std::string("a ") + what + " with an empty id");
  // An id is written into YAML and CSV files and read back (checkpoints, parameter
  // files, tables): letters, digits and _ . - only.
  if (!PlainName(id, true)) {
    throw ConfigError(origin, "", std::string(what) + " id " + Quoted(id) +
                                      ": only letters, digits, '_', '.' and '-' may be used (ids are written into YAML and CSV)");
  }
  const std::size_t i = IndexOf(v, id);
  if (i < v.size()) throw Duplicate(origin, what, id, origins[i]);
  v.push_back(std::move(p));
  origins.push_back(origin);
}

template <typename T>
const T* FindById(const std::vector<std::unique_ptr<T>>& v, const std::string& id) {
  const std::size_t i = IndexOf(v, id);
  return i < v.size() ? v[i].get() : nullptr;
}

template <typename T>
std::string OriginOf(const std::vector<std::unique_ptr<T>>& v, const std::vector<std::string>& origins, const T* p) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].get() == p) return origins[i];
  }
  return "";
}

template <typename T>
std::string Ids(const std::vector<std::unique_ptr<T>>& v) {
  std::string s;
  for (const auto& p : v) s += (s.empty() ? "" : ", ") + p->id();
  return s;
}

// Refuses (before anything moves) each id of `from` that `to` already has.
template <typename T>
void CheckMerge(const std::vector<std::unique_ptr<T>>& to, const std::vector<std::string>& to_origins,
                const std::vector<std::unique_ptr<T>>& from, const std::vector<std::string>& from_origins,
                const char* what) {
  for (std::size_t j = 0; j < from.size(); ++j) {
    const std::size_t i = IndexOf(to, from[j]->id());
    if (i < to.size()) throw Duplicate(from_origins[j], what, from[j]->id(), to_origins[i]);
  }
}

template <typename T>
void MoveAll(std::vector<std::unique_ptr<T>>& to, std::vector<std::string>& to_origins,
             std::vector<std::unique_ptr<T>>& from, std::vector<std::string>& from_origins) {
  for (std::size_t j = 0; j < from.size(); ++j) {
    to.push_back(std::move(from[j]));
    to_origins.push_back(std::move(from_origins[j]));
  }
  from.clear();
  from_origins.clear();
}
}  // namespace

std::string ParameterDeclarationProblem(const std::vector<ParameterSpec>& specs) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ParameterSpec& p = specs[i];
    std::string which = "parameter " + std::to_string(i + 1);
    if (!p.name.empty()) which.append(" '").append(p.name).append("'");
    if (p.name.empty()) return which + ": empty name";
    if (!PlainName(p.name, false)) {
      return which + ": only letters, digits and '_' may be used in a name (names are YAML keys and CSV columns)";
    }
    if (!seen.insert(p.name).second) return which + ": declared twice";
    const InitialDistribution& d = p.initial;
    if (d.kind == InitialDistribution::Kind::kUniform) {
      const std::string range = "initial range " + d.ToString();
      if (!std::isfinite(d.a) || !std::isfinite(d.b)) return which + ": " + range + " is not finite";
      if (d.a > d.b) return which + ": " + range + " is inverted (lower bound above upper)";
      if (d.a < 0) return which + ": " + range + " reaches below 0 (parameter values are >= 0)";
    } else if (!(std::isfinite(d.a) && d.a > 0)) {
      return which + ": initial exponential rate " + FormatDouble(d.a) + " is not a finite positive number";
    }
  }
  return "";
}

void Registry::Add(std::unique_ptr<Engine> e) { AddUnique(engines_, engine_origins_, std::move(e), origin_, "engine"); }
void Registry::Add(std::unique_ptr<ControllerPlugin> c) {
  FORMICA_THROW_UNLESS(c != nullptr, "controller");
  const std::string problem = ParameterDeclarationProblem(c->parameters());
  if (!problem.empty()) {
    throw ConfigError(origin_, "", std::string("controller ") + Quoted(c->id()) + ": invalid parameter declarations: " + problem);
  }
  const std::vector<std::string> setting_problems = SettingSpecProblems(c->settings());
  if (!setting_problems.empty()) {
    std::string all;
    for (const std::string& p : setting_problems) all += (all.empty() ? "" : "; ") + p;
    throw ConfigError(origin_, "", std::string("controller ") + Quoted(c->id()) + ": invalid setting declarations: " + all);
  }
  AddUnique(controllers_, controller_origins_, std::move(c), origin_, "controller");
}
void Registry::Add(std::unique_ptr<LayoutPlugin> l) { AddUnique(layouts_, layout_origins_, std::move(l), origin_, "layout"); }

const Engine* Registry::FindEngine(const std::string& id) const { return FindById(engines_, id); }
const ControllerPlugin* Registry::FindController(const std::string& id) const {
  return FindById(controllers_, id);
}
const LayoutPlugin* Registry::FindLayout(const std::string& id) const {
  return FindById(layouts_, id);
}

std::string Registry::Origin(const Engine* e) const { return OriginOf(engines_, engine_origins_, e); }
std::string Registry::Origin(const ControllerPlugin* c) const {
  return OriginOf(controllers_, controller_origins_, c);
}
std::string Registry::Origin(const LayoutPlugin* l) const { return OriginOf(layouts_, layout_origins_, l); }

void Registry::SetOrigin(const ControllerPlugin* c, std::string origin) {
  for (std::size_t i = 0; i < controllers_.size(); ++i) {
    if (controllers_[i].get() == c) {
      controller_origins_[i] = std::move(origin);
      return;
    }
  }
  FORMICA_THROW_UNLESS(false, "SetOrigin: not one of this registry's controllers");
}

void Registry::Merge(Registry&& other) {
  CheckMerge(engines_, engine_origins_, other.engines_, other.engine_origins_, "engine");
  CheckMerge(controllers_, controller_origins_, other.controllers_, other.controller_origins_, "controller");
  CheckMerge(layouts_, layout_origins_, other.layouts_, other.layout_origins_, "layout");
  MoveAll(engines_, engine_origins_, other.engines_, other.engine_origins_);
  MoveAll(controllers_, controller_origins_, other.controllers_, other.controller_origins_);
  MoveAll(layouts_, layout_origins_, other.layouts_, other.layout_origins_);
  for (LoadedPlugin& p : other.plugins_) plugins_.push_back(std::move(p));
  other.plugins_.clear();
}

const LoadedPlugin* Registry::FindPlugin(const std::string& canonical_path) const {
  for (const LoadedPlugin& p : plugins_) {
    if (p.path == canonical_path) return &p;
  }
  return nullptr;
}

std::string Registry::EngineIds() const { return Ids(engines_); }
std::string Registry::ControllerIds() const { return Ids(controllers_); }
std::string Registry::LayoutIds() const { return Ids(layouts_); }

}  // namespace formica
