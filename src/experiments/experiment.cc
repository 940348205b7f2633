#include "experiments/experiment.h"

#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <cstdlib>
#include <set>

#include "core/diagnostics.h"
#include "core/hash.h"

namespace formica::experiments {

namespace {

// A sweep value as a short, stable text (45, 0.4, ...).
std::string ValueText(const ConfigNode& n) { return n.AsString(); }

// Loads a condition's world, relocating its errors to the condition's line.
WorldSpec ConditionWorld(const ExperimentSpec& spec, const ConfigNode& at, const std::vector<ConfigOverride>& sets,
                         const Registry& registry) {
  try {
    return LoadWorldFile(spec.world_file, sets, registry);
  } catch (const ConfigError& e) {  // the first problem, when there are several
    at.Fail("this condition's world is invalid: " + e.field() + ": " + e.message());
  }
}

// A condition's name becomes a folder (runs/NAME), a file (genomes/NAME.yaml) and
// CSV cells: refuse what would leave the folder or is no file name.
void CheckPathName(const ConfigNode& at, const std::string& name) {
  auto refuse = [&](const std::string& why) {
    at.Fail("condition name '" + name + "' cannot name a folder: " + why);
  };
  if (name.empty()) refuse("it is empty");
  if (name.size() > 200) refuse("longer than 200 characters");
  if (name.front() == '.') refuse("it starts with '.'");
  if (name.find_first_of("/\\") != std::string::npos) refuse("it holds '/' or '\\'");
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) refuse("it holds a control character");
  }
}

}  // namespace

const Condition& ExperimentSpec::condition(const std::string& n) const {
  for (const Condition& c : conditions) {
    if (c.name == n) return c;
  }
  throw std::out_of_range("no condition named " + n);
}

std::uint64_t ReplicateSeed(const ExperimentSpec& spec, const std::string& condition, int r) {
  return DeriveSeed(DeriveSeed(spec.seed, Fnv1a(condition)), static_cast<std::uint64_t>(r));
}

EvaluationSeeds ValidationSeeds(const ExperimentSpec& spec, int i) {
  return SeedsForReplicate(DeriveSeed(spec.seed, Fnv1a("validation")), static_cast<std::uint64_t>(i));
}

EvaluationSeeds SwapSeeds(const ExperimentSpec& spec, int i) {
  return SeedsForReplicate(DeriveSeed(spec.seed, Fnv1a("swap")), static_cast<std::uint64_t>(i));
}

ExperimentSpec LoadExperiment(const std::string& path, bool quick, const Registry& registry) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  root.RequireMap();
  Diagnostics problems;  // every problem of the file, reported together
  problems.Try([&] {
    root.ExpectKeys({"name", "description", "world", "seed", "replicates", "ga", "validation_layouts",
                     "swap_layouts", "baseline", "swap_worlds", "curves", "conditions", "quick"});
  });
  ExperimentSpec s;
  s.file = path;
  problems.Try([&] {
    s.name = root.GetString("name", std::filesystem::path(path).stem().string());
    root.GetString("description", "");
  });
  // The world, relative to the experiment file.
  const bool world_ok = problems.Try([&] {
    const ConfigNode w = root.Child("world");
    std::filesystem::path p(w.AsString());
    if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
    s.world_file = p.lexically_normal().string();
    if (!std::filesystem::exists(s.world_file)) w.Fail("no such world file: " + s.world_file);
  });
  // Budgets.
  auto positive = [](const ConfigNode& n, long long max) {
    const long long v = n.AsInt();
    if (v < 1 || v > max) n.Fail("must be in [1, " + std::to_string(max) + "] (got " + std::to_string(v) + ")");
    return static_cast<int>(v);
  };
  // Reads one optional key with `read`, collecting its problem.
  auto key = [&](const ConfigNode& n, const char* k, const std::function<void(const ConfigNode&)>& read) {
    problems.Try([&] {
      if (auto v = n.Find(k)) read(*v);
    });
  };
  auto budgets = [&](const ConfigNode& n, bool is_quick) {
    key(n, "replicates", [&](const ConfigNode& v) { s.replicates = positive(v, 10000); });
    key(n, "validation_layouts", [&](const ConfigNode& v) { s.validation_layouts = positive(v, 1000000); });
    key(n, "swap_layouts", [&](const ConfigNode& v) { s.swap_layouts = positive(v, 1000000); });
    problems.Try([&] {
      auto ga = is_quick ? std::optional<ConfigNode>(n) : n.Find("ga");
      if (!ga) return;
      if (!is_quick) {
        problems.Try([&] {
          ga->ExpectKeys({"optimizer", "population", "generations", "evaluations", "crossover_rate", "mutation_rate",
                          "mutation_sd"});
        });
      }
      key(*ga, "population", [&](const ConfigNode& v) { s.settings.population = positive(v, 1000000); });
      key(*ga, "generations", [&](const ConfigNode& v) { s.generations = positive(v, 1000000); });
      key(*ga, "evaluations", [&](const ConfigNode& v) { s.evaluations = positive(v, 100000); });
      if (is_quick) return;
      key(*ga, "optimizer", [&](const ConfigNode& v) {
        s.optimizer = v.AsString();
        if (s.optimizer != "ga" && s.optimizer != "cmaes") v.Fail("unknown optimizer (known: ga, cmaes)");
      });
      for (auto [k, field] : {std::pair{"crossover_rate", &s.settings.crossover_rate},
                              {"mutation_rate", &s.settings.mutation_rate}, {"mutation_sd", &s.settings.mutation_sd}}) {
        key(*ga, k, [&, field = field](const ConfigNode& v) {
          *field = v.AsDouble();
          if (*field < 0 || *field > 1) v.Fail("must be in [0, 1]");
        });
      }
    });
  };
  key(root, "seed", [&](const ConfigNode& v) {
    const long long seed = v.AsInt();
    if (seed < 0) v.Fail("must be in [0, " + std::to_string(std::numeric_limits<long long>::max()) + "] (got " + std::to_string(seed) + ")");
    s.seed = static_cast<std::uint64_t>(seed);
  });
  budgets(root, false);
  if (quick) {
    problems.Try([&] {
      if (auto q = root.Find("quick")) {
        problems.Try([&] {
          q->ExpectKeys({"replicates", "population", "generations", "evaluations", "validation_layouts", "swap_layouts"});
        });
        budgets(*q, true);
      }
    });
  }
  problems.Try([&] {
    if (s.optimizer == "cmaes" && s.settings.population < 5) root.Child("ga").Fail("CMA-ES needs a population of at least 5");
  });

  // Conditions: named ones and sweeps over one world key.
  std::set<std::string> names;
  auto add = [&](const ConfigNode& at, std::string name, std::vector<ConfigOverride> sets) {
    CheckPathName(at, name);
    if (!names.insert(name).second) at.Fail("duplicate condition name '" + name + "'");
    // Both sigma readings in one condition is ambiguous: refuse it here, at the condition.
    bool cells = false, metres = false;
    for (const ConfigOverride& o : sets) {
      cells = cells || o.path == "errors.positional_sigma_cells";
      metres = metres || o.path == "errors.positional_sigma_m";
    }
    if (cells && metres) at.Fail("sets both errors.positional_sigma_cells and errors.positional_sigma_m; choose one reading");
    // Without a world (its problem is reported) a condition cannot be loaded.
    if (!world_ok) return;
    Condition c{std::move(name), sets, ConditionWorld(s, at, sets, registry)};
    // Every condition evolves the experiment's controller (the swap and the tables
    // compare genomes of one controller), and that controller has something to evolve.
    if (!s.conditions.empty() && c.world.controller_id != s.conditions.front().world.controller_id) {
      at.Fail("this condition runs controller '" + c.world.controller_id + "', the first runs '" +
              s.conditions.front().world.controller_id + "': every condition must evolve the same controller");
    }
    if (c.world.controller->parameters().empty()) {
      at.Fail("controller '" + c.world.controller_id + "' declares no evolvable parameters: nothing to evolve");
    }
    s.conditions.push_back(std::move(c));
  };
  problems.Try([&] {
    const ConfigNode list = root.Child("conditions");
    const std::vector<ConfigNode> items = list.Elements();
    if (items.empty()) list.Fail("needs at least one condition");
    for (const ConfigNode& item : items) {
      problems.Try([&] {
        item.RequireMap();
        if (item.Has("sweep")) {
          item.ExpectKeys({"sweep", "values", "set"});
          const std::string k = item.Child("sweep").AsString();
          const ConfigNode values = item.Child("values");
          const std::vector<ConfigNode> vs = values.Elements();
          if (vs.empty()) values.Fail("an empty sweep: give at least one value");
          std::vector<ConfigOverride> common;
          if (auto set = item.Find("set")) {
            for (const std::string& sk : set->Keys()) common.push_back({sk, set->Child(sk).AsString()});
          }
          const std::string short_key = k.substr(k.rfind('.') + 1);
          std::vector<std::pair<double, std::string>> seen;  // numbers so far, and how they were written
          for (const ConfigNode& v : vs) {
            problems.Try([&] {
              // Values written differently but equal as numbers (0.1, 0.10, 1e-1) are one condition.
              const std::string text = ValueText(v);
              char* end = nullptr;
              const double x = std::strtod(text.c_str(), &end);
              if (end != text.c_str() && *end == '\0') {
                for (const auto& [y, written] : seen) {
                  if (x == y) v.Fail("the value " + text + " equals " + written + ", given before in this sweep: each value once");
                }
                seen.emplace_back(x, text);
              }
              std::vector<ConfigOverride> sets = common;
              sets.push_back({k, ValueText(v)});
              add(v, short_key + "=" + ValueText(v), sets);
            });
          }
        } else {
          item.ExpectKeys({"name", "set"});
          std::vector<ConfigOverride> sets;
          if (auto set = item.Find("set")) {
            set->RequireMap();
            for (const std::string& sk : set->Keys()) sets.push_back({sk, set->Child(sk).AsString()});
          }
          add(item, item.Child("name").AsString(), sets);
        }
      });
    }
  });

  // The swap and the curves name conditions.
  auto known = [&](const ConfigNode& n) {
    const std::string v = n.AsString();
    if (!names.count(v)) n.Fail("no condition named '" + v + "'");
    return v;
  };
  problems.Try([&] {
    if (root.Has("baseline")) {
      s.baseline = known(root.Child("baseline"));
    } else if (!s.conditions.empty()) {
      s.baseline = s.conditions.front().name;
    }
  });
  problems.Try([&] {
    if (auto sw = root.Find("swap_worlds")) {
      for (const ConfigNode& n : sw->Elements()) problems.Try([&] { s.swap_worlds.push_back(known(n)); });
    } else {
      for (const Condition& c : s.conditions) {
        if (c.name != s.baseline) s.swap_worlds.push_back(c.name);
      }
    }
  });
  problems.Try([&] {
    if (auto cv = root.Find("curves")) {
      for (const ConfigNode& n : cv->Elements()) problems.Try([&] { s.curves.push_back(known(n)); });
    } else {
      for (const Condition& c : s.conditions) s.curves.push_back(c.name);
    }
  });
  problems.ThrowIfAny();
  return s;
}

}  // namespace formica::experiments
