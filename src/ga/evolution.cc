#include "ga/evolution.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/config.h"
#include "core/hash.h"
#include "core/io.h"

namespace formica::ga {

namespace {

namespace fs = std::filesystem;

constexpr const char* kMagic = "formica-checkpoint 1";


// The settings a checkpoint must agree with, as "key value" lines.
std::vector<std::pair<std::string, std::string>> Identity(const EvolutionOptions& o, const WorldSpec& w) {
  std::string genes;
  for (const ParameterSpec& s : w.controller->parameters()) genes += (genes.empty() ? "" : ",") + s.name;
  std::vector<std::pair<std::string, std::string>> id = {
      {"world_hash", Hex64(w.hash)},
      {"controller", w.controller_id},
      {"genes", genes},
      {"optimizer", o.optimizer},
      {"population", std::to_string(o.settings.population)},
      {"generations", std::to_string(o.generations)},
      {"evaluations", std::to_string(o.evaluations)},
      {"seed", std::to_string(o.settings.seed)},
      {"crossover_rate", FormatDouble(o.settings.crossover_rate)},
      {"mutation_rate", FormatDouble(o.settings.mutation_rate)},
      {"mutation_sd", FormatDouble(o.settings.mutation_sd)},
      {"cmaes_sigma0", FormatDouble(o.settings.cmaes_sigma0)},
  };
  // Genomes the first population starts from: their count and a hash of their values
  // (only where there are some, so that earlier checkpoints still match).
  if (!o.settings.initial.empty()) {
    std::string values;
    for (const Genome& g : o.settings.initial) {
      for (double v : g.values) values += FormatDouble(v) + ",";
      values += ";";
    }
    id.emplace_back("initial", std::to_string(o.settings.initial.size()) + " " + Hex64(Fnv1a(values)));
  }
  // The plug-ins loaded, by name and file hash (only where there are some, as above).
  if (!o.plugins.empty()) id.emplace_back("plugins", o.plugins);
  return id;
}

// A checkpoint: identity, the world file as first given, the next generation,
// the CSV so far and the optimiser's state, sealed by a hash of all of it.
struct Checkpoint {
  std::vector<std::pair<std::string, std::string>> identity;
  std::string world_file;
  int next_generation = 0;
  std::string csv;
  std::string state;
};

std::string Section(const std::string& name, const std::string& body) {
  return name + " " + std::to_string(body.size()) + "\n" + body + "\n";
}

std::string Serialize(const Checkpoint& c) {
  std::string s = std::string(kMagic) + "\n";
  for (const auto& [k, v] : c.identity) s += k + " " + v + "\n";
  s += Section("world_file", c.world_file);
  s += "next_generation " + std::to_string(c.next_generation) + "\n";
  s += Section("csv", c.csv);
  s += Section("state", c.state);
  return s + "seal " + Hex64(Fnv1a(s)) + "\n";
}

Checkpoint Parse(const std::string& path, const std::string& text) {
  auto corrupt = [&](const std::string& why) { return ConfigError(path, "checkpoint", "corrupt checkpoint: " + why); };
  // The seal first: any change or truncation shows there.
  const auto seal_at = text.rfind("seal ");
  if (seal_at == std::string::npos || text.substr(seal_at) != "seal " + Hex64(Fnv1a(text.substr(0, seal_at))) + "\n") {
    throw corrupt("its seal does not match its contents (truncated or edited)");
  }
  std::istringstream is(text.substr(0, seal_at));
  std::string line;
  if (!std::getline(is, line) || line != kMagic) throw corrupt("not a formica checkpoint");
  Checkpoint c;
  auto read_section = [&](const std::string& name) {
    std::string word;
    std::size_t n = 0;
    if (!(is >> word >> n) || word != name) throw corrupt("missing section " + name);
    is.get();
    // A size is checked against what is left before anything is allocated.
    const auto at = is.tellg();
    const std::size_t left = at < 0 ? 0 : seal_at - static_cast<std::size_t>(at);
    if (n > left) {
      throw ConfigError(path, name,
                        "corrupt checkpoint: section " + name + " claims " + std::to_string(n) + " bytes, " +
                            std::to_string(left) + " are left");
    }
    std::string body(n, '\0');
    if (!is.read(body.data(), static_cast<std::streamsize>(n))) throw corrupt("truncated section " + name);
    is.get();
    return body;
  };
  // Identity lines until the world_file section.
  while (true) {
    const auto pos = is.tellg();
    std::string key;
    if (!(is >> key)) throw corrupt("truncated header");
    if (key == "world_file") {
      is.seekg(pos);
      break;
    }
    std::string value;
    std::getline(is, value);
    if (!value.empty() && value[0] == ' ') value.erase(0, 1);
    c.identity.emplace_back(key, value);
  }
  c.world_file = read_section("world_file");
  std::string word;
  if (!(is >> word >> c.next_generation) || word != "next_generation") throw corrupt("missing next_generation");
  is.get();
  c.csv = read_section("csv");
  c.state = read_section("state");
  return c;
}

// The value `c`'s identity gives `key`, or nullptr where it names none.
const std::string* IdentityValue(const Checkpoint& c, const std::string& key) {
  for (const auto& [k, v] : c.identity) {
    if (k == key) return &v;
  }
  return nullptr;
}

// Refuses a resume unless the checkpoint `saved` names the same settings as this run
// (`now`), each with the same value: one that either names and the other does not
// (a start from given genomes) counts as changed.
void CheckIdentity(const std::string& path, const Checkpoint& saved, const Checkpoint& now) {
  const auto refuse = [&](const std::string& key, const std::string& was, const std::string& asks) {
    throw ConfigError(path, key,
                      "the checkpoint was made with " + key + " = " + was + ", this run asks for " + asks +
                          "; resume with the same settings or choose another --out");
  };
  for (const auto& [k, v] : saved.identity) {
    if (!IdentityValue(now, k)) refuse(k, v, "none");
  }
  for (const auto& [k, v] : now.identity) {
    const std::string* was = IdentityValue(saved, k);
    if (!was || *was != v) refuse(k, was ? *was : "(absent)", v);
  }
}

// Checks a parsed checkpoint's generations against its own CSV: the header is
// this controller's, there is one row per generation done, numbered 1..next.
void CheckGenerations(const std::string& path, const Checkpoint& c, const std::vector<ParameterSpec>& specs,
                      int generations) {
  auto fail = [&](const std::string& field, const std::string& why) {
    return ConfigError(path, field, "corrupt checkpoint: " + why);
  };
  if (c.next_generation < 0 || c.next_generation > generations) {
    throw fail("next_generation", "next_generation " + std::to_string(c.next_generation) + " is outside [0, " +
                                      std::to_string(generations) + "]");
  }
  const std::string header = GenerationsHeader(specs);
  if (c.csv.compare(0, header.size(), header) != 0) throw fail("csv", "the generations table's header is not this run's");
  std::istringstream rows(c.csv.substr(header.size()));
  int n = 0;
  for (std::string line; std::getline(rows, line);) {
    if (line.empty()) continue;
    ++n;
    GenerationRecord r;
    try {
      r = ParseGenerationRow(line, specs.size());
    } catch (const std::exception& e) {
      throw fail("csv", "row " + std::to_string(n) + ": " + e.what());
    }
    if (n > c.next_generation) {
      throw fail("next_generation", "next_generation " + std::to_string(c.next_generation) +
                                        " but the generations table has more rows");
    }
    if (r.generation != n) {
      throw fail("csv", "row " + std::to_string(n) + " is generation " + std::to_string(r.generation) +
                            " (next_generation " + std::to_string(c.next_generation) + ")");
    }
  }
  if (n != c.next_generation) {
    throw fail("next_generation", "next_generation " + std::to_string(c.next_generation) + " but the generations table has " +
                                      std::to_string(n) + " rows");
  }
}

std::string Row(const GenerationRecord& r, int evaluations) {
  std::ostringstream os;
  const double e = evaluations;
  os << r.generation << "," << r.evaluations << "," << FormatDouble(r.best) << "," << FormatDouble(r.mean) << ","
     << FormatDouble(r.sd) << "," << FormatDouble(r.best / e) << "," << FormatDouble(r.mean / e) << ","
     << FormatDouble(r.sd / e) << "," << r.failed;
  for (double v : r.best_genome.values) os << "," << FormatDouble(v);
  for (double v : r.mean_genome.values) os << "," << FormatDouble(v);
  os << "\n";
  return os.str();
}

std::string GenomeFile(const WorldSpec& w, const Genome& g, const std::string& what, const GenerationRecord& r,
                       const EvolutionOptions& o, const std::string& world_file) {
  std::ostringstream h;
  h << what << " of generation " << r.generation << " of a formica evolve run\n"
    << "(optimizer " << o.optimizer << ", world " << world_file << ", seed " << o.settings.seed << ", population "
    << o.settings.population << ", " << o.evaluations << " evaluations per team per generation).\n"
    << "Generation " << r.generation << ": best fitness " << FormatDouble(r.best) << ", mean "
    << FormatDouble(r.mean) << " (sums over " << o.evaluations << " evaluations; per evaluation "
    << FormatDouble(r.best / o.evaluations) << " and " << FormatDouble(r.mean / o.evaluations) << ").";
  return GenomeToYaml(w.controller->parameters(), g, w.controller_id, h.str());
}

// The record of the CSV's last row.
GenerationRecord LastRecord(const std::string& csv, std::size_t genes) {
  const auto end = csv.find_last_not_of('\n');
  const auto start = csv.rfind('\n', end) + 1;
  return ParseGenerationRow(csv.substr(start, end + 1 - start), genes);
}

// Summarises one evaluated generation.
GenerationRecord Summarize(int g, long spent, const std::vector<Genome>& pop, const std::vector<double>& fitness,
                           int failed) {
  GenerationRecord r;
  r.generation = g + 1;
  r.evaluations = spent;
  r.failed = failed;
  const double n = static_cast<double>(fitness.size());
  std::size_t best = 0;
  double sum = 0;
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    sum += fitness[i];
    if (fitness[i] > fitness[best]) best = i;  // the first of equals
  }
  r.best = fitness[best];
  r.mean = sum / n;
  double ss = 0;
  for (double f : fitness) ss += (f - r.mean) * (f - r.mean);
  r.sd = fitness.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  r.best_genome = pop[best];
  r.mean_genome.values.assign(pop.front().values.size(), 0.0);
  for (const Genome& p : pop) {
    for (std::size_t j = 0; j < p.values.size(); ++j) r.mean_genome.values[j] += p.values[j];
  }
  for (double& v : r.mean_genome.values) v /= n;
  // A gene so large that its sum overflows (accepted values reach 1.8e308): the mean of
  // the values each divided by n instead (only there, so every other mean keeps its bits).
  for (std::size_t j = 0; j < r.mean_genome.values.size(); ++j) {
    if (std::isfinite(r.mean_genome.values[j])) continue;
    double m = 0;
    for (const Genome& p : pop) m += p.values[j] / n;
    r.mean_genome.values[j] = m;
  }
  return r;
}

}  // namespace

EvaluationSeeds GenerationSeeds(std::uint64_t seed, int g, int team, int e) {
  const auto G = static_cast<std::uint64_t>(g);
  const std::uint64_t layout = DeriveSeed(DeriveSeed(DeriveSeed(seed, StreamTag::kLayout), G), static_cast<std::uint64_t>(e));
  const std::uint64_t behaviour = DeriveSeed(
      DeriveSeed(DeriveSeed(DeriveSeed(seed, StreamTag::kBehaviour), G), static_cast<std::uint64_t>(team)),
      static_cast<std::uint64_t>(e));
  return EvaluationSeeds{layout, behaviour};
}

std::string GenerationRow(const GenerationRecord& record, int evaluations) { return Row(record, evaluations); }

GenerationRecord ParseGenerationRow(const std::string& line, std::size_t genes) {
  std::vector<double> v;
  std::istringstream ls(line);
  // Every cell a number (an empty statistic, of one team, reads as NaN); every gene finite,
  // so a damaged or hand-edited table is refused naming the column, never read as 0.
  for (std::string cell; std::getline(ls, cell, ',');) {
    const std::size_t k = v.size();
    const std::optional<double> x = cell.empty() && k < 9 ? std::optional<double>(NAN) : ParseDouble(cell);
    if (!x) throw std::runtime_error("generations.csv row: column " + std::to_string(k + 1) + " is not a number ('" + cell + "')");
    if (k >= 9 && !std::isfinite(*x)) {
      const std::size_t j = (k - 9) % std::max<std::size_t>(genes, 1);
      throw std::runtime_error("generations.csv row: column " + std::to_string(k + 1) + " (" + (k - 9 < genes ? "best" : "mean") +
                               " gene " + std::to_string(j + 1) + ") is not a finite number ('" + cell + "')");
    }
    v.push_back(*x);
  }
  if (v.size() != 9 + 2 * genes) {
    throw std::runtime_error("generations.csv row has " + std::to_string(v.size()) + " columns, expected " +
                             std::to_string(9 + 2 * genes));
  }
  for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{8}}) {
    if (!(v[k] >= 0 && v[k] <= 2e9 && v[k] == std::floor(v[k]))) {
      throw std::runtime_error("generations.csv row: column " + std::to_string(k + 1) + " is no count (" + FormatDouble(v[k]) + ")");
    }
  }
  GenerationRecord r;
  r.generation = static_cast<int>(v[0]);
  r.evaluations = static_cast<long>(v[1]);
  r.best = v[2];
  r.mean = v[3];
  r.sd = v[4];
  r.failed = static_cast<int>(v[8]);
  r.best_genome.values.assign(v.begin() + 9, v.begin() + 9 + static_cast<long>(genes));
  r.mean_genome.values.assign(v.begin() + 9 + static_cast<long>(genes), v.end());
  return r;
}

std::string GenerationsHeader(const std::vector<ParameterSpec>& specs) {
  std::string h = "generation,evaluations,best,mean,sd,best_per_eval,mean_per_eval,sd_per_eval,failed";
  for (const ParameterSpec& s : specs) h += ",best." + s.name;
  for (const ParameterSpec& s : specs) h += ",mean." + s.name;
  return h + "\n";
}

GenerationRecord RunEvolution(const EvolutionOptions& o, const WorldSpec& world, BatchEvaluator& evaluator,
                              EvolutionObserver* observer) {
  const fs::path dir(o.out_dir);
  const fs::path ckpt_path = dir / "checkpoint";
  const auto& specs = world.controller->parameters();
  if (o.generations < 1) throw ConfigError("--generations", "generations", "must be >= 1");
  if (o.evaluations < 1) throw ConfigError("--evaluations", "evaluations", "must be >= 1");

  std::unique_ptr<Optimizer> opt = MakeOptimizer(o.optimizer, specs, o.settings);
  Checkpoint ck;
  ck.identity = Identity(o, world);
  ck.world_file = o.world_file;
  ck.csv = GenerationsHeader(specs);

  // Resume from the checkpoint, refuse to overwrite another run.
  const bool have_checkpoint = fs::exists(ckpt_path);
  if (have_checkpoint && !o.resume) {
    throw ConfigError(ckpt_path.string(), "--out",
                      "this folder holds a run already; pass --resume to continue it or choose another --out");
  }
  if (have_checkpoint) {
    const Checkpoint saved = Parse(ckpt_path.string(), ReadFile(ckpt_path.string()));
    CheckIdentity(ckpt_path.string(), saved, ck);
    CheckGenerations(ckpt_path.string(), saved, specs, o.generations);
    try {
      opt->LoadState(saved.state);
    } catch (const std::exception& e) {
      throw ConfigError(ckpt_path.string(), "state", std::string("corrupt checkpoint: ") + e.what());
    }
    ck = saved;
  }
  fs::create_directories(dir);
  RemoveStaleTempFiles(dir.string());  // what a killed run was writing

  GenerationRecord last;
  const auto t_start = std::chrono::steady_clock::now();
  const int first = ck.next_generation;
  std::ofstream timing(dir / "timing.log", std::ios::app);
  for (int g = ck.next_generation; g < o.generations; ++g) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Genome>& pop = opt->population();
    // Every team on the generation's shared layouts, each with its own streams.
    std::vector<EvaluationTask> tasks;
    tasks.reserve(pop.size() * static_cast<std::size_t>(o.evaluations));
    for (std::size_t t = 0; t < pop.size(); ++t) {
      for (int e = 0; e < o.evaluations; ++e) {
        tasks.push_back({t, GenerationSeeds(o.settings.seed, g, static_cast<int>(t), e)});
      }
    }
    const std::vector<EvaluationResult> results = evaluator.EvaluateAll(world, pop, tasks);
    // The failure policy first: a generation beyond it is not recorded.
    const std::string what = "generation " + std::to_string(g + 1);
    auto label = [&](std::size_t k) {
      return "team " + std::to_string(tasks[k].genome) + ", evaluation " + std::to_string(k % static_cast<std::size_t>(o.evaluations));
    };
    const FailureCount failures = PoliceBatch(results, o.failures, what, label, o.warnings);
    // Fitness: the sum over a team's completed evaluations, scaled to all E when some failed.
    std::vector<double> fitness(pop.size(), 0.0);
    std::vector<int> completed(pop.size(), 0);
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      if (!results[k].ok) continue;
      fitness[tasks[k].genome] += results[k].collected;
      ++completed[tasks[k].genome];
    }
    for (std::size_t t = 0; t < pop.size(); ++t) {
      if (completed[t] > 0 && completed[t] < o.evaluations) fitness[t] = fitness[t] * o.evaluations / completed[t];
    }
    const long spent = static_cast<long>(g + 1) * static_cast<long>(tasks.size());
    last = Summarize(g, spent, pop, fitness, failures.failed);
    ck.csv += Row(last, o.evaluations);

    // Breed (not after the last generation), then save everything atomically:
    // the checkpoint is the truth, the other files are rewritten from it.
    if (g + 1 < o.generations) opt->Tell(fitness);
    ck.next_generation = g + 1;
    ck.state = opt->SaveState();
    WriteFileAtomic(ckpt_path.string(), Serialize(ck));
    WriteFileAtomic((dir / "generations.csv").string(), ck.csv);
    WriteFileAtomic((dir / "best.yaml").string(), GenomeFile(world, last.best_genome, "Best genome", last, o, ck.world_file));
    WriteFileAtomic((dir / "mean.yaml").string(), GenomeFile(world, last.mean_genome, "Per-gene mean genome", last, o, ck.world_file));

    // Timings go to their own log, never into the results.
    const auto t1 = std::chrono::steady_clock::now();
    const double gen_s = std::chrono::duration<double>(t1 - t0).count();
    const double total_s = std::chrono::duration<double>(t1 - t_start).count();
    const double rate = static_cast<double>(tasks.size()) * (g + 1 - first) / std::max(total_s, 1e-9);
    timing << "generation " << last.generation << " wall_s " << gen_s << " evaluations_per_s "
           << tasks.size() / std::max(gen_s, 1e-9) << " threads " << evaluator.parallelism() << "\n";
    timing.flush();
    if (observer) {
      const double left = (o.generations - g - 1) * static_cast<double>(tasks.size()) / std::max(rate, 1e-9);
      observer->OnGeneration(last, o.generations, rate, left);
      if (observer->StopRequested()) break;
    }
  }
  if (first == o.generations) {
    // Already finished (perhaps killed between writing the checkpoint and the
    // other files): rebuild every output from the checkpoint's last row.
    last = LastRecord(ck.csv, specs.size());
    WriteFileAtomic((dir / "generations.csv").string(), ck.csv);
    WriteFileAtomic((dir / "best.yaml").string(), GenomeFile(world, last.best_genome, "Best genome", last, o, ck.world_file));
    WriteFileAtomic((dir / "mean.yaml").string(), GenomeFile(world, last.mean_genome, "Per-gene mean genome", last, o, ck.world_file));
    last.generation = 0;  // nothing was run
  }
  return last;
}

}  // namespace formica::ga
