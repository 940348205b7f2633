#pragma once
// Small worlds and a scriptable controller for tests (Box2D's b2DefaultWorldDef
// habit: a default definition, override one field).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "app/builtins.h"
#include "core/registry.h"
#include "core/world_spec.h"

namespace formica::testing {

/// The paper's grid world as YAML; tests append or --set what they change.
inline const char* kPaperGridYaml = R"(
engine: grid
arena: {cells: 90, size_m: 10.0}
nest: {cell: [45, 45]}
robots: {count: 6, controller: formica.cpfa}
layout: {type: power_law}
evaluation: {ticks: 6750}
errors: {positional_sigma_cells: 0, detection_miss_rate: 0}
)";

/// The dotted paths of every mapping in a YAML tree ("" for the top).
inline void MappingPaths(const YAML::Node& n, const std::string& path, std::vector<std::string>& out) {
  if (!n.IsMap()) return;
  out.push_back(path);
  for (auto it = n.begin(); it != n.end(); ++it) {
    MappingPaths(it->second, path.empty() ? it->first.Scalar() : path + "." + it->first.Scalar(), out);
  }
}

/// A registry with the built-ins (and whatever a test adds).
inline Registry& TestRegistry() {
  static Registry r = BuiltinRegistry();
  return r;
}

/// The default grid world with overrides ("errors.detection_miss_rate=1", ...).
inline WorldSpec DefaultGridWorld(const std::vector<std::string>& sets = {},
                                  Registry& registry = TestRegistry()) {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
  return ReadWorldSpec(ConfigNode::LoadString(kPaperGridYaml, "test-world.yaml", o), registry);
}

/// A controller whose every decision is a test's function; records nothing itself.
struct Script {
  std::function<Trip(int, const Observation&)> begin;
  std::function<bool(int, const Observation&)> give_up_travel;
  std::function<void(int, const Observation&)> arrived;
  std::function<SearchAction(int, const Observation&)> search_step;
  std::function<void(int, const Observation&, int)> picked_up;
  std::function<Trip(int, const Observation&, const NestVisit&)> at_nest;
  std::function<void(const TeamContext&)> made;  ///< told the context when the team is made
};

class ScriptedTeam final : public TeamController {
 public:
  explicit ScriptedTeam(const Script& s) : s_(s) {}
  Trip Begin(int i, const Observation& o) override { return s_.begin ? s_.begin(i, o) : Trip{TripKind::kUninformed, o.p_WR_est}; }
  bool GiveUpTravel(int i, const Observation& o) override { return s_.give_up_travel ? s_.give_up_travel(i, o) : false; }
  void Arrived(int i, const Observation& o) override { if (s_.arrived) s_.arrived(i, o); }
  SearchAction SearchStep(int i, const Observation& o) override { return s_.search_step ? s_.search_step(i, o) : SearchAction{}; }
  void PickedUp(int i, const Observation& o, int c) override { if (s_.picked_up) s_.picked_up(i, o, c); }
  Trip AtNest(int i, const Observation& o, const NestVisit& v) override {
    return s_.at_nest ? s_.at_nest(i, o, v) : Trip{TripKind::kUninformed, o.p_WR_est};
  }

 private:
  const Script& s_;
};

/// A plug-in ("test.scripted") running the Script it points to. No parameters.
class ScriptedPlugin final : public ControllerPlugin {
 public:
  explicit ScriptedPlugin(const Script* script) : script_(script) {}
  std::string id() const override { return "test.scripted"; }
  std::string description() const override { return "test controller"; }
  const std::vector<ParameterSpec>& parameters() const override { return none_; }
  std::unique_ptr<TeamController> MakeTeam(const Genome&, const TeamContext& context) const override {
    if (script_->made) script_->made(context);
    return std::make_unique<ScriptedTeam>(*script_);
  }

 private:
  const Script* script_;
  std::vector<ParameterSpec> none_;
};

/// A world driven by `script`, with `robots` robots and overrides.
struct ScriptedWorld {
  Script script;
  Registry registry = BuiltinRegistry();
  WorldSpec world;
  explicit ScriptedWorld(int robots = 1, const std::vector<std::string>& sets = {}) {
    registry.Add(std::make_unique<ScriptedPlugin>(&script));
    std::vector<std::string> all{"robots.controller=test.scripted", "robots.count=" + std::to_string(robots)};
    all.insert(all.end(), sets.begin(), sets.end());
    world = DefaultGridWorld(all, registry);
  }
};

}  // namespace formica::testing
