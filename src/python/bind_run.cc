// load_world(), evaluate(), evolve(), compare(), read_trace(): the commands' own code paths
// (app/commands.h), called in this process, their tables returned as numpy arrays.
#include <cmath>
#include <optional>
#include <sstream>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "app/commands.h"
#include "app/emergent.h"
#include "app/trace_reader.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "core/io.h"
#include "core/plugin_loader.h"
#include "ga/failures.h"
#include "python/module.h"

namespace formica::python {

namespace {

template <typename T, typename U = T>
py::array_t<T> Array(const std::vector<U>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) m(static_cast<py::ssize_t>(i)) = static_cast<T>(v[i]);
  return a;
}

py::list Strings(const std::vector<std::string>& v) {
  py::list out;
  for (const std::string& s : v) out.append(s);
  return out;
}

std::vector<ConfigOverride> Overrides(const std::vector<std::string>& sets) {
  std::vector<ConfigOverride> out;
  for (const std::string& s : sets) out.push_back(ConfigOverride::Parse(s));
  return out;
}

// A world file by path or shipped name, its plug-in libraries loaded (as the CLI does
// before reading it).
WorldSpec LoadWorld(const std::string& world, const std::vector<std::string>& sets) {
  app::LoadCommandPlugins({}, {world}, TheRegistry());
  return LoadWorldFile(world, Overrides(sets), TheRegistry());
}

py::dict WorldInfo(const std::string& path, const std::vector<std::string>& sets) {
  QuietCall quiet;
  const std::string file = ResolveWorldArgument(path, "world");
  const WorldSpec w = LoadWorld(file, sets);
  py::dict d;
  d["file"] = file;
  d["engine"] = w.engine_id;
  d["controller"] = w.controller_id;
  d["layout"] = w.layout_id;
  d["robots"] = w.robots;
  d["duration_s"] = w.duration_s;
  d["resources"] = w.layout->resource_count();
  d["arena_size_m"] = w.arena.size_m;
  d["cells"] = w.arena.cells;
  py::list params;
  for (const ParameterSpec& p : w.controller->parameters()) params.append(p.name);
  d["parameters"] = params;
  return d;
}

// A genome given as a dict {name: value} or a sequence in declaration order, checked
// against the controller's parameters as a parameter file is (every name, nothing else,
// finite and >= 0), the errors naming the parameter.
Genome GenomeFrom(py::handle params, const WorldSpec& w) {
  const std::vector<ParameterSpec>& specs = w.controller->parameters();
  const std::string where = "params";
  auto number = [&](py::handle v, const std::string& name) {
    if (py::isinstance<py::bool_>(v) || py::isinstance<py::str>(v) || PyNumber_Check(v.ptr()) != 1) {
      throw ConfigError(where, name, "is " + py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>() +
                                         ", not a number");
    }
    return py::reinterpret_borrow<py::object>(v).cast<double>();
  };
  Genome g;
  if (py::isinstance<py::dict>(params)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(params);
    std::string names;
    for (const ParameterSpec& s : specs) names += (names.empty() ? "" : ", ") + s.name;
    for (const auto& [k, v] : d) {
      const std::string name = py::str(k).cast<std::string>();
      bool known = false;
      for (const ParameterSpec& s : specs) known = known || s.name == name;
      if (!known) {
        throw ConfigError(where, name, "is not a parameter of controller '" + w.controller_id + "' (its parameters: " + names + ")");
      }
    }
    for (const ParameterSpec& s : specs) {
      if (!d.contains(s.name)) throw ConfigError(where, s.name, "missing (controller '" + w.controller_id + "' needs " + names + ")");
      g.values.push_back(number(d[py::str(s.name)], s.name));
    }
  } else {
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(params);
    if (static_cast<std::size_t>(py::len(seq)) != specs.size()) {
      throw ConfigError(where, "", std::to_string(py::len(seq)) + " values for controller '" + w.controller_id + "', which has " +
                                       std::to_string(specs.size()) + " parameters");
    }
    for (std::size_t i = 0; i < specs.size(); ++i) g.values.push_back(number(seq[i], specs[i].name));
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (!std::isfinite(g.values[i]) || g.values[i] < 0) {
      throw ConfigError(where, specs[i].name, "must be finite and >= 0 (got " + FormatDouble(g.values[i]) + ")");
    }
  }
  return g;
}

py::dict Columns(const app::EvaluationTable& t) {
  py::dict c;
  c["replicate"] = Array<std::uint64_t>(t.replicate);
  c["layout_seed"] = Array<std::uint64_t>(t.layout_seed);
  c["behaviour_seed"] = Array<std::uint64_t>(t.behaviour_seed);
  c["ok"] = Array<bool>(t.ok);
  c["collected"] = Array<std::int64_t>(t.collected);
  for (std::size_t m = 0; m < t.metric_columns.size(); ++m) {
    c[py::str(t.metric_columns[m])] = Array<double>(t.metrics[m]);  // NaN where a row has none
  }
  c["failure"] = Strings(t.failure);
  return c;
}

py::dict Evaluate(const std::string& world, const std::vector<std::string>& sets, py::object params, int replicates,
                  std::uint64_t seed, int threads, std::int64_t first_replicate, double max_failed, const std::string& out,
                  const std::string& trace, const std::string& trace_replicates, const std::vector<std::string>& argv) {
  QuietCall quiet;
  app::EvaluateOptions o;
  o.world = ResolveWorldArgument(world, "world");
  o.sets = sets;
  o.replicates = replicates;
  o.seed = seed;
  o.threads = threads;
  o.first_replicate = first_replicate;
  o.max_failed = max_failed;
  o.out = out;
  o.trace = trace;
  o.trace_replicates = trace_replicates;
  o.format = "quiet";
  if (py::isinstance<py::str>(params)) {
    o.params = ResolveParamsArgument(params.cast<std::string>(), "params");
  } else {
    o.genome = GenomeFrom(params, LoadWorld(o.world, sets));
    o.params = "<Python>";
  }
  std::optional<app::EvaluateRun> run;
  {
    py::gil_scoped_release free;  // Python controllers take it back for each decision
    app::LoadCommandPlugins({}, {o.world}, TheRegistry());
    run.emplace(app::RunEvaluation(o, TheRegistry(), argv));
  }
  const ga::FailurePolicy policy{o.max_failed};
  const auto first = static_cast<std::uint64_t>(o.first_replicate);
  auto label = [first](std::size_t i) { return "replicate " + std::to_string(first + i); };
  std::ostringstream failures;
  const ga::FailureCount count = ga::PoliceBatch(run->results, policy, "evaluate", label, &failures);
  py::dict r;
  r["columns"] = Columns(run->table);
  r["failed"] = count.failed;
  std::string described = failures.str();
  if (!described.empty()) described.pop_back();  // its line end
  r["failures"] = described;
  r["wall_s"] = run->wall_s;
  r["engine"] = run->world.engine_id;
  r["controller"] = run->world.controller_id;
  r["emergent_json"] = app::HasEmergent(run->results.front()) ? app::EmergentErrors(run->results).dump() : std::string();
  return r;
}

// Tells the Python callback of each generation; a False from it, or an exception, stops the
// run where it is (its checkpoint written), the exception raised once the run is left.
class CallbackObserver final : public ga::EvolutionObserver {
 public:
  CallbackObserver(py::object callback, std::vector<std::string> genes, int evaluations, std::string header)
      : callback_(std::move(callback)), genes_(std::move(genes)), evaluations_(evaluations), header_(std::move(header)) {}
  void OnGeneration(const ga::GenerationRecord& r, int generations, double rate, double left) override {
    py::gil_scoped_acquire gil;
    try {
      py::dict row;
      std::istringstream head(header_), cells(ga::GenerationRow(r, evaluations_));
      for (std::string h, c; std::getline(head, h, ',') && std::getline(cells, c, ',');) {
        while (!h.empty() && (h.back() == '\n' || h.back() == '\r')) h.pop_back();
        const std::optional<double> v = ParseDouble(c);  // an empty cell (one team's sd) is NaN
        row[py::str(h)] = v ? *v : std::nan("");
      }
      py::dict best, mean;
      for (std::size_t i = 0; i < genes_.size(); ++i) {
        best[py::str(genes_[i])] = r.best_genome.values[i];
        mean[py::str(genes_[i])] = r.mean_genome.values[i];
      }
      py::dict g;
      g["generation"] = r.generation;
      g["generations"] = generations;
      g["row"] = row;
      g["best_genome"] = best;
      g["mean_genome"] = mean;
      g["evaluations_per_s"] = rate;
      g["seconds_left"] = left;
      const py::object answer = callback_(g);
      if (!answer.is_none() && !answer.cast<bool>()) stop_ = true;
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      stop_ = true;
    } catch (const py::cast_error&) {
      PyErr_SetString(PyExc_TypeError, "the evolve callback must return None, True or False");
      error_.emplace();
      stop_ = true;
    }
  }
  bool StopRequested() const override { return stop_; }
  /// Raises what the callback raised, if it did (call with the GIL held).
  void Rethrow() {
    if (error_) throw std::move(*error_);
  }

 private:
  py::object callback_;
  std::vector<std::string> genes_;
  int evaluations_;
  std::string header_;
  bool stop_ = false;
  std::optional<py::error_already_set> error_;
};

}  // namespace

void BindRun(py::module_& m) {
  m.def("_world_info", &WorldInfo, py::arg("path"), py::arg("sets"));
  m.def("_evaluate", &Evaluate);
  m.def("_load_params", [](const std::string& world, const std::vector<std::string>& sets, const std::string& params) {
    QuietCall quiet;
    const WorldSpec w = LoadWorld(ResolveWorldArgument(world, "world"), sets);
    const std::vector<ParameterSpec>& specs = w.controller->parameters();
    const Genome g = LoadGenomeFile(ResolveParamsArgument(params, "params"), specs, w.controller_id, &TheRegistry(), w.file);
    py::dict d;
    for (std::size_t i = 0; i < specs.size(); ++i) d[py::str(specs[i].name)] = g.values[i];
    return d;
  }, py::arg("world"), py::arg("sets"), py::arg("params"));
  m.def("_read_trace", [](const std::string& dir) {
    QuietCall quiet;
    const app::TraceColumns t = app::ReadTraceFolder(dir);
    py::dict d;
    d["header_json"] = t.header.dump();
    d["robots"] = t.robots;
    d["samples"] = t.samples;
    d["sample_period_s"] = t.sample_period_s;
    for (const auto& [name, col] : {std::pair{"x", &t.x}, {"y", &t.y}, {"yaw", &t.yaw}, {"x_est", &t.x_est},
                                    {"y_est", &t.y_est}, {"yaw_est", &t.yaw_est}, {"target_x", &t.target_x},
                                    {"target_y", &t.target_y}}) {
      d[name] = Array<float>(*col);
    }
    for (const auto& [name, col] : {std::pair{"mode", &t.mode}, {"carrying", &t.carrying}, {"trip", &t.trip}, {"state", &t.state}}) {
      d[name] = Array<std::uint8_t>(*col);
    }
    d["modes"] = Strings(t.modes);
    d["trips"] = Strings(t.trips);
    d["states"] = Strings(t.states);
    std::vector<double> tx, ty, tc;
    std::vector<int> tr;
    for (const auto& g : t.tags) tx.push_back(g.x), ty.push_back(g.y), tc.push_back(g.collected_s), tr.push_back(g.robot);
    d["tags"] = py::dict(py::arg("x") = Array<double>(tx), py::arg("y") = Array<double>(ty),
                         py::arg("collected_s") = Array<double>(tc), py::arg("robot") = Array<std::int32_t>(tr));
    std::vector<double> et, ex, ey, exe, eye, ev;
    std::vector<int> er, eg, eo;
    std::vector<std::string> ek;
    for (const auto& e : t.events) {
      et.push_back(e.t_s), ex.push_back(e.x), ey.push_back(e.y), exe.push_back(e.x_est), eye.push_back(e.y_est);
      ev.push_back(e.value), er.push_back(e.robot), eg.push_back(e.tag), eo.push_back(e.other), ek.push_back(e.kind);
    }
    d["events"] = py::dict(py::arg("t_s") = Array<double>(et), py::arg("robot") = Array<std::int32_t>(er),
                           py::arg("kind") = Strings(ek), py::arg("x") = Array<double>(ex), py::arg("y") = Array<double>(ey),
                           py::arg("x_est") = Array<double>(exe), py::arg("y_est") = Array<double>(eye),
                           py::arg("value") = Array<double>(ev), py::arg("tag") = Array<std::int32_t>(eg),
                           py::arg("other") = Array<std::int32_t>(eo));
    return d;
  }, py::arg("dir"));
  m.def("_evolve", [](const std::string& world, const std::vector<std::string>& sets, const std::string& out, int population,
                      int generations, int evaluations, const std::string& optimizer, std::uint64_t seed, int threads,
                      double crossover_rate, double mutation_rate, double mutation_sd, double sigma0,
                      const std::vector<std::string>& initial, bool resume, double max_failed, py::object callback,
                      const std::vector<std::string>& argv) {
    QuietCall quiet;
    app::EvolveOptions o;
    o.world = ResolveWorldArgument(world, "world");
    o.sets = sets;
    o.out = out;
    o.population = population;
    o.generations = generations;
    o.evaluations = evaluations;
    o.optimizer = optimizer;
    o.seed = seed;
    o.threads = threads;
    o.crossover_rate = crossover_rate;
    o.mutation_rate = mutation_rate;
    o.mutation_sd = mutation_sd;
    o.sigma0 = sigma0;
    for (const std::string& f : initial) o.initial.push_back(ResolveParamsArgument(f, "initial"));
    o.resume = resume;
    o.max_failed = max_failed;
    std::optional<CallbackObserver> observer;
    if (!callback.is_none()) {
      const WorldSpec w = LoadWorld(o.world, sets);
      std::vector<std::string> genes;
      for (const ParameterSpec& p : w.controller->parameters()) genes.push_back(p.name);
      observer.emplace(callback, genes, evaluations, ga::GenerationsHeader(w.controller->parameters()));
    }
    app::EvolveOutcome outcome;
    {
      py::gil_scoped_release free;
      app::LoadCommandPlugins({}, {o.world}, TheRegistry());
      outcome = app::Evolve(o, TheRegistry(), argv, nullptr, observer ? &*observer : nullptr);
    }
    if (observer) observer->Rethrow();
    py::dict r;
    r["generation"] = outcome.last.generation;
    r["stopped"] = observer && observer->StopRequested();
    r["wall_s"] = outcome.wall_s;
    return r;
  });
  m.def("_compare", [](const std::vector<std::string>& params, const std::vector<std::string>& worlds,
                       const std::vector<std::string>& sets, int replicates, std::uint64_t seed, int threads,
                       const std::string& out, bool figures, double max_failed, const std::vector<std::string>& argv) {
    QuietCall quiet;
    app::CompareOptions o;
    for (const std::string& p : params) o.params.push_back(ResolveParamsArgument(p, "params"));
    for (const std::string& w : worlds) o.worlds.push_back(ResolveWorldArgument(w, "worlds"));
    o.sets = sets;
    o.replicates = replicates;
    o.seed = seed;
    o.threads = threads;
    o.out = out;
    o.no_figures = !figures;
    o.max_failed = max_failed;
    py::gil_scoped_release free;
    app::LoadCommandPlugins({}, o.worlds, TheRegistry());
    app::RunCompare(o, TheRegistry(), argv);
  });
}

}  // namespace formica::python
