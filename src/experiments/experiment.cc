#include "experiments/experiment.h"

#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <cstdlib>
#include <set>

#include "core/diagnostics.h"
#include "core/hash.h"
#include "core/schema.h"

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

namespace {

// The budget keys, the same under the file's root (and ga:) and flat under quick:.
template <typename Section>
void DeclareBudgets(Schema<ExperimentSpec>& s, const Section& at) {
  s.Integer(at("replicates"), &ExperimentSpec::replicates, "", 1, 10000, "GA runs per condition");
  s.Integer(at("validation_layouts"), &ExperimentSpec::validation_layouts, "", 1, 1000000,
            "fresh layouts each replicate's final genome is re-evaluated on");
  s.Integer(at("swap_layouts"), &ExperimentSpec::swap_layouts, "", 1, 1000000, "layouts of the swap test");
}

// The experiment file's keys; `quick`: those of its quick: section instead (the budget alone).
Schema<ExperimentSpec> ExperimentKeys(bool quick) {
  Schema<ExperimentSpec> s;
  const auto ga = [quick](const char* k) { return std::string(quick ? "" : "ga.") + k; };
  const auto root = [](const char* k) { return std::string(k); };
  if (!quick) {
    s.Custom({"name", KeyType::kString, "", {}, {}, "the file's name", {}, "the experiment's name"},
             [](const ConfigNode& n, ExperimentSpec& e) { e.name = n.AsString(); });
    s.Custom({"description", KeyType::kString, "", {}, {}, "\"\"", {}, "free text"},
             [](const ConfigNode& n, ExperimentSpec&) { n.AsString(); });
    // (The world and the conditions, required, are read below.)
    s.Joined({"world", KeyType::kPath, "", {}, {}, "required", {}, "the world file, relative to the experiment file"});
    s.Custom({"seed", KeyType::kInteger, "", Interval::AtLeast(0), {}, "1", {}, "the master seed"},
             [](const ConfigNode& v, ExperimentSpec& e) {
               const long long seed = v.AsInt();
               if (seed < 0) {
                 v.Fail("must be in [0, " + std::to_string(std::numeric_limits<long long>::max()) + "] (got " +
                        std::to_string(seed) + ")");
               }
               e.seed = static_cast<std::uint64_t>(seed);
             });
  }
  DeclareBudgets(s, root);
  if (!quick) {
    s.Choice(ga("optimizer"), &ExperimentSpec::optimizer, {{"ga", std::string("ga")}, {"cmaes", std::string("cmaes")}},
             "the study's GA or CMA-ES");
  }
  s.Integer(ga("population"), [](ExperimentSpec& e) -> int& { return e.settings.population; }, "", 1, 1000000,
            "teams per generation");
  s.Integer(ga("generations"), &ExperimentSpec::generations, "", 1, 1000000, "generations per GA run");
  s.Integer(ga("evaluations"), &ExperimentSpec::evaluations, "", 1, 100000, "evaluations per team and generation");
  if (!quick) {
    s.Number(ga("crossover_rate"), [](ExperimentSpec& e) -> double& { return e.settings.crossover_rate; }, "",
             Interval::Closed(0, 1), "the GA's crossover rate");
    s.Number(ga("mutation_rate"), [](ExperimentSpec& e) -> double& { return e.settings.mutation_rate; }, "",
             Interval::Closed(0, 1), "the GA's mutation rate per parameter");
    s.Number(ga("mutation_sd"), [](ExperimentSpec& e) -> double& { return e.settings.mutation_sd; }, "",
             Interval::Closed(0, 1), "the GA's mutation sd, relative to the gene's value");
    // Read with the conditions, whose names they are.
    s.Joined({"baseline", KeyType::kString, "", {}, {}, "the first condition", {}, "the condition whose genome is swapped"});
    s.Joined({"swap_worlds", KeyType::kList, "", {}, {}, "every other condition", {}, "the conditions the swap runs in"});
    s.Joined({"curves", KeyType::kList, "", {}, {}, "every condition", {}, "the conditions whose F(c) curves are drawn"});
    s.Joined({"conditions", KeyType::kList, "", {}, {}, "required", {},
              "named conditions {name, set: {KEY: VALUE, ...}} and sweeps {sweep: KEY, values: [...], set: {...}}; a sweep makes one condition per value, named KEY=VALUE by the key's last name"});
    s.Joined({"quick", KeyType::kMapping, "", {}, {}, "{}", {}, "the budget --quick runs (its keys as the budget's, flat)"});
  }
  return s;
}

// Adds the conditions (named ones and sweeps over one world key), each world loaded.
class ConditionReader {
 public:
  ConditionReader(ExperimentSpec& s, bool world_ok, const Registry& registry, Diagnostics& problems)
      : s_(s), world_ok_(world_ok), registry_(registry), problems_(problems) {}

  void Read(const ConfigNode& root) {
    const ConfigNode list = root.Child("conditions");
    const std::vector<ConfigNode> items = list.Elements();
    if (items.empty()) list.Fail("needs at least one condition");
    for (const ConfigNode& item : items) {
      problems_.Try([&] {
        item.RequireMap();
        if (item.Has("sweep")) return Sweep(item);
        item.ExpectKeys({"name", "set"});
        std::vector<ConfigOverride> sets;
        if (auto set = item.Find("set")) {
          set->RequireMap();
          for (const std::string& sk : set->Keys()) sets.push_back({sk, set->Child(sk).AsString()});
        }
        Add(item, item.Child("name").AsString(), sets);
      });
    }
  }

  const std::set<std::string>& names() const { return names_; }

 private:
  void Sweep(const ConfigNode& item) {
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
      problems_.Try([&] {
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
        Add(v, short_key + "=" + ValueText(v), sets);
      });
    }
  }

  void Add(const ConfigNode& at, std::string name, std::vector<ConfigOverride> sets) {
    CheckPathName(at, name);
    if (!names_.insert(name).second) at.Fail("duplicate condition name '" + name + "'");
    // Both sigma readings in one condition is ambiguous: refuse it here, at the condition.
    bool cells = false, metres = false;
    for (const ConfigOverride& o : sets) {
      cells = cells || o.path == "errors.positional_sigma_cells";
      metres = metres || o.path == "errors.positional_sigma_m";
    }
    if (cells && metres) at.Fail("sets both errors.positional_sigma_cells and errors.positional_sigma_m; choose one reading");
    // Without a world (its problem is reported) a condition cannot be loaded.
    if (!world_ok_) return;
    Condition c{std::move(name), sets, ConditionWorld(s_, at, sets, registry_)};
    // Every condition evolves the experiment's controller (the swap and the tables
    // compare genomes of one controller), and that controller has something to evolve.
    if (!s_.conditions.empty() && c.world.controller_id != s_.conditions.front().world.controller_id) {
      at.Fail("this condition runs controller '" + c.world.controller_id + "', the first runs '" +
              s_.conditions.front().world.controller_id + "': every condition must evolve the same controller");
    }
    if (c.world.controller->parameters().empty()) {
      at.Fail("controller '" + c.world.controller_id + "' declares no evolvable parameters: nothing to evolve");
    }
    s_.conditions.push_back(std::move(c));
  }

  ExperimentSpec& s_;
  bool world_ok_;
  const Registry& registry_;
  Diagnostics& problems_;
  std::set<std::string> names_;
};

// The swap's baseline and worlds and the curves, which name conditions (defaults: the first,
// every other, every one).
void ReadConditionLists(const ConfigNode& root, const std::set<std::string>& names, ExperimentSpec& s,
                        Diagnostics& problems) {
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
  const auto list = [&](const char* key, std::vector<std::string>& out, bool baseline_too) {
    problems.Try([&] {
      if (auto l = root.Find(key)) {
        for (const ConfigNode& n : l->Elements()) problems.Try([&] { out.push_back(known(n)); });
      } else {
        for (const Condition& c : s.conditions) {
          if (baseline_too || c.name != s.baseline) out.push_back(c.name);
        }
      }
    });
  };
  list("swap_worlds", s.swap_worlds, false);
  list("curves", s.curves, true);
}

}  // namespace

std::vector<KeyDoc> ExperimentFileKeys() {
  std::vector<KeyDoc> docs = ExperimentKeys(false).Docs();
  for (KeyDoc& k : ExperimentKeys(true).Docs({}, "quick.")) {
    k.fallback = "the file's " + k.name.substr(6);
    docs.push_back(k);
  }
  return docs;
}

ExperimentSpec LoadExperiment(const std::string& path, bool quick, const Registry& registry) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  root.RequireMap();
  Diagnostics problems;  // every problem of the file, reported together
  ExperimentSpec s;
  s.file = path;
  s.name = std::filesystem::path(path).stem().string();
  ExperimentKeys(false).Read(root, s, problems);
  if (quick) {
    if (auto q = root.Find("quick")) ExperimentKeys(true).Read(*q, s, problems);
  }
  // The world, relative to the experiment file.
  const bool world_ok = problems.Try([&] {
    const ConfigNode w = root.Child("world");
    std::filesystem::path p(w.AsString());
    if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
    s.world_file = p.lexically_normal().string();
    if (!std::filesystem::exists(s.world_file)) w.Fail("no such world file: " + s.world_file);
  });
  problems.Try([&] {
    if (s.optimizer == "cmaes" && s.settings.population < 5) root.Child("ga").Fail("CMA-ES needs a population of at least 5");
  });
  ConditionReader conditions(s, world_ok, registry, problems);
  problems.Try([&] { conditions.Read(root); });
  ReadConditionLists(root, conditions.names(), s, problems);
  problems.ThrowIfAny();
  return s;
}

}  // namespace formica::experiments
