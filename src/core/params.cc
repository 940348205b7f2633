#include "core/params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/diagnostics.h"
#include "core/registry.h"

namespace formica {

std::string InitialDistribution::ToString() const {
  if (kind == Kind::kUniform) return "U(" + FormatDouble(a) + ", " + FormatDouble(b) + ")";
  return "Exp(rate " + FormatDouble(a) + ")";
}

void ValidateGenome(const std::vector<ParameterSpec>& specs, const Genome& genome) {
  if (genome.values.size() != specs.size()) {
    throw std::invalid_argument("genome has " + std::to_string(genome.values.size()) +
                                " values, the controller declares " +
                                std::to_string(specs.size()));
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const double v = genome.values[i];
    if (!std::isfinite(v) || v < 0) {
      throw std::invalid_argument(specs[i].name + ": must be finite and >= 0 (got " +
                                  FormatDouble(v) + ")");
    }
  }
}

namespace {
// Whether every key is the name of one of the parameters.
bool AllParameters(const std::vector<std::string>& keys, const std::vector<ParameterSpec>& specs) {
  for (const std::string& k : keys) {
    bool found = false;
    for (const ParameterSpec& p : specs) found = found || p.name == k;
    if (!found) return false;
  }
  return true;
}

// The controller a parameter file is for: the one it names, else the registered one
// whose parameters its keys all are (when they are not all the world's controller's);
// the world's controller when it cannot tell.
std::string ControllerOfFile(const ConfigNode& root, const std::vector<ParameterSpec>& specs,
                             const std::string& controller_id, const Registry* registry) {
  if (auto c = root.Find("controller")) return c->AsString();
  const std::vector<std::string> keys = root.Keys();
  if (registry == nullptr || keys.empty() || AllParameters(keys, specs)) return controller_id;
  const std::string other = ControllerWithParameters(keys, *registry);
  return other.empty() ? controller_id : other;
}
}  // namespace

std::string ParameterFileController(const std::string& path, const std::string& default_controller,
                                    const Registry& registry) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  const ControllerPlugin* c = registry.FindController(default_controller);
  static const std::vector<ParameterSpec> kNone;
  if (!root.IsMap()) return default_controller;
  return ControllerOfFile(root, c ? c->parameters() : kNone, default_controller, &registry);
}

std::string ControllerWithParameters(const std::vector<std::string>& keys, const Registry& registry) {
  if (keys.empty()) return "";
  for (const auto& plugin : registry.controllers()) {
    if (AllParameters(keys, plugin->parameters())) return plugin->id();
  }
  return "";
}

Genome ReadGenome(const ConfigNode& root, const std::vector<ParameterSpec>& specs,
                  const std::string& controller_id, const Registry* registry,
                  const std::string& world_file) {
  root.RequireMap();
  // The controller first: a file for another one fails on every key, for one reason.
  const std::string file_controller = ControllerOfFile(root, specs, controller_id, registry);
  if (file_controller != controller_id) {
    std::string world = "the world uses '" + controller_id + "'";
    if (!world_file.empty()) world += " (" + world_file + ")";
    if (registry != nullptr && registry->FindController(file_controller) == nullptr) {
      world += "; no controller '" + file_controller + "' is registered (a plug-in's? load it with --plugin)";
    }
    if (auto c = root.Find("controller")) {
      c->Fail("parameters are for controller '" + file_controller + "', " + world);
    }
    root.Fail("these are parameters of controller '" + file_controller + "' (every key is one of its), " + world);
  }
  // Then every problem of the file at once.
  Diagnostics problems;
  std::vector<std::string> allowed{"controller"};
  for (const ParameterSpec& s : specs) allowed.push_back(s.name);
  problems.Try([&] { root.ExpectKeys(allowed); });
  Genome g;
  for (const ParameterSpec& s : specs) {
    double v = 0;
    problems.Try([&] {
      const ConfigNode n = root.Child(s.name);
      v = n.AsDouble();
      if (v < 0) n.Fail("must be >= 0 (got " + FormatDouble(v) + ")");
    });
    g.values.push_back(v);
  }
  problems.ThrowIfAny();
  return g;
}

Genome LoadGenomeFile(const std::string& path, const std::vector<ParameterSpec>& specs,
                      const std::string& controller_id, const Registry* registry,
                      const std::string& world_file) {
  return ReadGenome(ConfigNode::LoadFile(path), specs, controller_id, registry, world_file);
}

std::string GenomeToYaml(const std::vector<ParameterSpec>& specs, const Genome& genome,
                         const std::string& controller_id, const std::string& header) {
  std::ostringstream os;
  if (!header.empty()) {
    std::istringstream hs(header);
    for (std::string line; std::getline(hs, line);) os << "# " << line << "\n";
  }
  os << "controller: " << controller_id << "\n";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    os << specs[i].name << ": " << FormatDouble(genome.values[i]) << "  # " << specs[i].symbol
       << ", " << specs[i].unit << "\n";
  }
  return os.str();
}

}  // namespace formica
