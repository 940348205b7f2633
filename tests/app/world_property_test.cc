// The class behind issue 14's world-file defects: for every numeric key of the world
// schema (the world's own keys, each engine's and each layout plug-in's, walked from
// the lists `formica plugins` prints, so a new key is covered as soon as it exists)
// and every hostile value, a world either loads and runs, the value being one the key
// allows, or is refused with a ConfigError at the --set override (or file:line) naming
// the key. Nothing else may be thrown.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/engine.h"
#include "core/params.h"
#include "core/world_spec.h"
#include "tests/app/cli_support.h"
#include "tests/test_worlds.h"

namespace formica {
namespace {

using formica::testing::TestRegistry;

const std::vector<std::string> kValues = {"0",      "-1",    ".nan",   ".inf",
                                          "-.inf",  "1e300", "1e-300", "9223372036854775808"};

// The values of kValues each key allows (all others must be refused), by key, or by
// "engine:key" where an engine differs. A key absent here allows none of them.
const std::map<std::string, std::set<std::string>>& Legal() {
  static const std::map<std::string, std::set<std::string>> legal = {
      {"nest.cell", {"0"}},  // [0, 45]: on the lattice (a grid nest may lie on the border)
      {"physics:nest.cell", {}},  // ... but a physics nest's disc would cross the fence
      {"errors.positional_sigma_cells", {"0", "1e-300"}},
      {"errors.positional_sigma_m", {"0", "1e-300"}},
      {"errors.detection_miss_rate", {"0", "1e-300"}},
      {"errors.neighbour_miss_rate", {"0", "1e-300"}},
      {"physics:errors.neighbour_miss_rate", {}},  // the grid's measured model: refused by the physics engine
      {"errors.robot_bias.scale_sd", {"0", "1e-300"}},
      {"errors.robot_bias.heading_sd_deg", {"0", "1e-300"}},
      {"physics:errors.robot_bias.scale_sd", {}},  // the grid's: the physics world's biases emerge
      {"physics:errors.robot_bias.heading_sd_deg", {}},
      {"grid.count_ticks", {"0"}},  // 0: the return begins at once after a find (the study's)
      {"layout.singles", {"0"}},
      {"layout.piles.count", {"0"}},  // a group of no piles
      {"physics.joint_erp", {"1e-300"}},
      {"physics.contact_erp", {"1e-300"}},
      {"physics.gravity_m_s2", {"1e-300"}},
      {"physics.nest_radius_m", {"1e-300"}},
      {"physics.floor_friction", {"0", "1e-300"}},
      {"physics.tag.friction", {"0", "1e-300"}},
      {"physics.tag.margin_m", {"1e-300"}},
      {"robot.wheel_friction", {"1e-300"}},
      {"robot.body_friction", {"0", "1e-300"}},
      {"robot.gripper_reach_m", {"1e-300"}},
      {"robot.approach_timeout_s", {"1e-300"}},
      {"robot.beacon_range_m", {"0", "1e-300"}},
      {"robot.heading_gain", {"1e-300"}},
      {"robot.drop_radius_m", {"0"}},  // 0: off; any other needs robot.collection: read (paper-physics grips)
      {"robot.sweep.steps", {"0"}},    // 0: one continuous turn
      {"robot.sweep.step_deg", {"1e-300"}},
      {"sensing.camera.noise_sigma", {"0", "1e-300"}},
      {"sensing.camera.exposure_s", {"0", "1e-300"}},
      {"sensing.camera.shot_sigma", {"0", "1e-300"}},
      {"sensing.camera.defocus_px", {"0", "1e-300"}},
      {"sensing.camera.light_amplitude", {"0", "1e-300"}},
      {"sensing.camera.light_seed", {"0"}},
      {"sensing.footprint.miss_rate", {"0", "1e-300"}},
      {"sensing.encoder.ticks_per_rev", {"0"}},  // 0: exact; else whole ticks, at least 1
      {"sensing.encoder.slip_sigma", {"0", "1e-300"}},
      {"sensing.compass.sigma_deg", {"0", "1e-300"}},
      {"sensing.compass.bias_sigma_deg", {"0", "1e-300"}},
      {"sensing.range.max_m", {}},  // must exceed the avoidance distance (0.25 m here)
      {"sensing.range.sigma_m", {"0", "1e-300"}},
      {"sensing.range.fov_deg", {"0", "1e-300"}},
      {"sensing.range.avoid_distance_m", {"1e-300"}},
      {"robot.motor.speed_sd", {"0", "1e-300"}},
      {"robot.motor.imbalance_sd", {"0", "1e-300"}},
      {"robot.motor.sag_per_h", {"0", "1e-300"}},
      {"robot.motor.turn_sd", {"0", "1e-300"}},
      {"sensing.compass.deviation1_sd_deg", {"0", "1e-300"}},
      {"sensing.compass.deviation2_sd_deg", {"0", "1e-300"}},
      {"sensing.compass.resolution_deg", {"0", "1e-300"}},
      {"sensing.nest_fix.range_sigma_m", {"0", "1e-300"}},
      {"sensing.nest_fix.range_max_m", {"1e-300"}},
      {"sensing.nest_fix.bearing_sigma_deg", {"0", "1e-300"}},
  };
  return legal;
}

// One key to try, with how a value is written into it.
struct Probe {
  std::string key;   // the name the key is known by (and must be blamed by)
  std::string path;  // the --set path
  std::string Set(const std::string& v) const {
    if (key == "nest.cell") return path + "=[" + v + ", 45]";
    if (key == "layout.piles.count") return path + "=[{count: " + v + ", size: 1}]";
    if (key == "layout.piles.size") return path + "=[{count: 1, size: " + v + "}]";
    return path + "=" + v;
  }
};

// The numeric keys of a world of `engine` whose layout is `layout`.
std::vector<Probe> NumericKeys(const Engine& engine, const LayoutPlugin& layout) {
  std::vector<KeyDoc> docs = WorldKeys();
  for (const KeyDoc& k : engine.keys()) docs.push_back(k);
  for (const KeyDoc& k : layout.keys()) docs.push_back(k);
  std::vector<Probe> out;
  for (const KeyDoc& k : docs) {
    // (A declared range follows the type: "number in [0, 1)".)
    if (k.type.rfind("number", 0) == 0 || k.type.rfind("integer", 0) == 0 || k.type.rfind("[x, y]", 0) == 0) {
      out.push_back({k.name, k.name});
    } else if (k.type.rfind("list of {", 0) == 0) {
      // Each numeric field of the list's items ("list of {count, size}").
      const std::string fields = k.type.substr(9, k.type.size() - 10);
      std::size_t from = 0;
      while (from < fields.size()) {
        std::size_t comma = fields.find(',', from);
        if (comma == std::string::npos) comma = fields.size();
        std::string f = fields.substr(from, comma - from);
        f.erase(0, f.find_first_not_of(' '));
        out.push_back({k.name + "." + f, k.name});
        from = comma + 1;
      }
    }
  }
  return out;
}

// A world file and the overrides that keep its evaluations short.
struct BaseWorld {
  std::string file;
  std::vector<std::string> sets;
};

// The world file's text without its `errors:` section (so that either sigma reading
// can be set alone; the shipped worlds give positional_sigma_cells).
std::string WithoutErrors(const std::string& file) {
  std::istringstream in(formica::testing::Slurp(file));
  std::string out, line;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (line.rfind("errors:", 0) == 0) {
      skipping = true;
      continue;
    }
    if (skipping && !line.empty() && line[0] != ' ' && line[0] != '#') skipping = false;
    if (!skipping) out += line + "\n";
  }
  return out;
}

BaseWorld Base(const std::string& engine) {
  if (engine == "grid") return {FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml", {"evaluation.ticks=200"}};
  return {FORMICA_SOURCE_DIR "/worlds/paper-physics.yaml", {"evaluation.duration_s=1", "robots.count=2"}};
}

// True if override `set` touches what `key` also sets (the evaluation length is one thing).
bool Clashes(const std::string& set, const std::string& key) {
  const std::string path = set.substr(0, set.find('='));
  const auto section = [](const std::string& k) { return k.substr(0, k.find('.')); };
  return path == key || (section(path) == "evaluation" && section(key) == "evaluation");
}

// Tests that every numeric key, in a grid and a physics world and with every layout
// type, either takes a hostile value it allows (and the world runs) or refuses it
// with a ConfigError at the override naming the key (issue 14: the class of 1, 4, 5, 7, 16).
TEST(WorldProperty, EveryNumericKeyTakesOrRefusesEveryHostileValue) {
  const Registry& registry = TestRegistry();
  int loaded = 0, refused = 0;
  std::set<std::string> seen;
  for (const char* engine_id : {"grid", "physics"}) {
    const Engine* engine = registry.FindEngine(engine_id);
    ASSERT_NE(engine, nullptr);
    const BaseWorld base = Base(engine_id);
    const std::string text = WithoutErrors(base.file);
    ASSERT_EQ(text.find("positional_sigma"), std::string::npos);
    for (const auto& layout : registry.layouts()) {
      for (const Probe& probe : NumericKeys(*engine, *layout)) {
        seen.insert(probe.key);
        for (const std::string& value : kValues) {
          std::vector<ConfigOverride> o;
          for (const std::string& s : base.sets) {
            if (!Clashes(s, probe.path)) o.push_back(ConfigOverride::Parse(s));
          }
          o.push_back(ConfigOverride::Parse("layout.type=" + layout->id()));
          const std::string set = probe.Set(value);
          o.push_back(ConfigOverride::Parse(set));
          const std::string what = std::string(engine_id) + " world, layout " + layout->id() + ", --set " + set;
          auto legal = Legal().find(std::string(engine_id) + ":" + probe.key);
          if (legal == Legal().end()) legal = Legal().find(probe.key);
          const bool allowed = legal != Legal().end() && legal->second.count(value) > 0;
          std::vector<ConfigError> errors;
          try {
            const WorldSpec w = ReadWorldSpec(ConfigNode::LoadString(text, base.file, o), registry);
            ++loaded;
            EXPECT_TRUE(allowed) << what << ": loaded, but the key does not allow " << value;
            const Genome genome = LoadGenomeFile(FORMICA_SOURCE_DIR "/worlds/params/example.yaml",
                                                 w.controller->parameters(), w.controller_id);
            const EvaluationResult r = Evaluate(w, genome, SeedsForReplicate(1, 0));
            EXPECT_TRUE(r.ok) << what << ": loaded but its evaluation failed: " << r.failure;
            continue;
          } catch (const ConfigErrors& es) {
            errors = es.errors();
          } catch (const ConfigError& e) {
            errors = {e};
          } catch (const std::exception& e) {
            ADD_FAILURE() << what << ": threw " << typeid(e).name() << ": " << e.what();
            continue;
          }
          ++refused;
          EXPECT_FALSE(allowed) << what << ": refused a value the key allows: " << errors.front().what();
          bool named = false;
          std::string all;
          for (const ConfigError& e : errors) {
            named = named || (e.field().rfind(probe.path, 0) == 0 && e.location() == "--set " + set);
            all += std::string("\n  ") + e.what();
          }
          EXPECT_TRUE(named) << what << ": no error at the override naming " << probe.key << ":" << all;
        }
      }
    }
  }
  // The walk reached every kind of key.
  for (const char* k : {"arena.cells", "evaluation.ticks", "layout.singles", "layout.piles.size",
                        "physics.time_step_s", "robot.control_rate_hz", "sensing.camera.width"}) {
    EXPECT_TRUE(seen.count(k)) << k << " was not walked";
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(refused, 0);
}

// Tests that a hostile value given in the file itself is refused at its file:line.
TEST(WorldProperty, AHostileValueInTheFileIsRefusedAtItsLine) {
  for (const std::string key : {"arena.size_m", "evaluation.duration_s", "errors.detection_miss_rate"}) {
    for (const std::string& value : kValues) {
      const std::string section = key.substr(0, key.find('.'));
      const std::string yaml = "engine: grid\n" + section + ":\n  " + key.substr(key.find('.') + 1) + ": " + value + "\n";
      if (Legal().count(key) && Legal().at(key).count(value)) continue;
      try {
        ReadWorldSpec(ConfigNode::LoadString(yaml, "w.yaml"), TestRegistry());
        ADD_FAILURE() << key << "=" << value << " loaded";
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.location(), "w.yaml:3") << e.what();
        EXPECT_EQ(e.field(), key) << e.what();
      }
    }
  }
}

// Tests that the command line refuses hostile values before any work, with exit code 2
// and the override named on stderr.
TEST(WorldProperty, TheCommandLineRefusesHostileValuesWithExitCode2) {
  const std::filesystem::path dir = formica::testing::Scratch("world-property");
  const std::string params = FORMICA_SOURCE_DIR "/worlds/params/example.yaml";
  for (const auto& [world, set] : std::vector<std::pair<std::string, std::string>>{
           {"paper-grid.yaml", "evaluation.duration_s=1e300"},
           {"paper-grid.yaml", "layout.piles=[{count: 30000, size: 100000}]"},
           {"paper-physics.yaml", "arena.size_m=1e6"},
           {"paper-physics.yaml", "nest.cell=[0, 0]"},
           {"paper-physics.yaml", "physics.time_step_s=1e-7"}}) {
    const formica::testing::Outcome r = formica::testing::RunFormica(
        "evaluate --world " FORMICA_SOURCE_DIR "/worlds/" + world + " --params " + params + " --set '" + set + "'", dir);
    EXPECT_EQ(r.code, 2) << set << "\n" << r.err;
    EXPECT_NE(r.err.find("--set " + set), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace formica
