// The Python module formica._formica (docs/python.md); formica/__init__.py is its face.
#include <dlfcn.h>

#include <clocale>
#include <filesystem>
#include <sstream>

#include <pybind11/stl.h>

#include "app/builtins.h"
#include "app/manifest.h"
#include "app/output.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "ga/failures.h"
#include "python/module.h"
#include "python/py_controller.h"

namespace formica::python {

Registry& TheRegistry() {
  // Never destroyed: the Python controllers it holds must not outlive the interpreter's
  // teardown in a destructor, and worlds loaded with it point into it.
  static Registry* registry = new Registry(BuiltinRegistry());
  return *registry;
}

namespace {
std::ostringstream& Discard() {
  static std::ostringstream* sink = new std::ostringstream;
  return *sink;
}
}  // namespace

QuietCall::QuietCall() {
  if (InDecision()) {
    throw std::runtime_error("a formica function was called from inside a Python controller's decision; "
                             "call it before or after the evaluation");
  }
  saved_ = app::Out().rdbuf(Discard().rdbuf());
  locked_ = app::LockedOutFolders();
  const char* numeric = std::setlocale(LC_NUMERIC, nullptr);
  numeric_ = numeric ? numeric : "C";
  if (numeric_ != "C") std::setlocale(LC_NUMERIC, "C");
}

QuietCall::~QuietCall() {
  if (numeric_ != "C") std::setlocale(LC_NUMERIC, numeric_.c_str());
  app::Out().rdbuf(saved_);
  Discard().str("");
  app::ReleaseOutFolders(locked_);
}

namespace {

// The data folder above this module's own file: <build>/python/formica/_formica.so has
// <build>/share/formica, <prefix>/lib/python3.X/dist-packages/formica/_formica.so has
// <prefix>/share/formica.
std::string DataDirAboveModule() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&TheRegistry), &info) == 0 || info.dli_fname == nullptr) return "";
  std::error_code ec;
  std::filesystem::path p = std::filesystem::canonical(info.dli_fname, ec);
  if (ec) return "";
  for (int up = 0; up < 6 && p.has_parent_path() && p != p.parent_path(); ++up) {
    p = p.parent_path();
    const std::filesystem::path dir = p / "share" / "formica";
    if (std::filesystem::is_directory(dir / "worlds", ec)) return dir.string();
  }
  return "";
}

void BindTypes(py::module_& m) {
  py::class_<Rng>(m, "Rng", "A formica random stream (SplitMix64; src/core/random.h): the same draws on every machine")
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def("uniform", py::overload_cast<>(&Rng::Uniform), "uniform on [0, 1)")
      .def("uniform", py::overload_cast<double, double>(&Rng::Uniform), py::arg("low"), py::arg("high"), "uniform on [low, high)")
      .def("bernoulli", &Rng::Bernoulli, py::arg("p"), "True with probability p")
      .def("normal", py::overload_cast<>(&Rng::Normal), "standard normal")
      .def("normal", py::overload_cast<double, double>(&Rng::Normal), py::arg("mean"), py::arg("sd"))
      .def("exponential", &Rng::Exponential, py::arg("rate"), "exponential with mean 1/rate")
      .def("uniform_int", [](Rng& r, std::uint64_t n) {
            if (n == 0) throw py::value_error("uniform_int(n): n must be at least 1");
            return r.UniformInt(n);
          }, py::arg("n"), "uniform on 0..n-1");

  py::class_<Observation>(m, "Observation", "what a robot knows when a decision is due (docs/plugins.md)")
      .def_readonly("time_s", &Observation::time_s, "simulated time since the evaluation started, s")
      .def_property_readonly("position", [](const Observation& o) { return py::make_tuple(o.p_WR_est.x(), o.p_WR_est.y()); },
                             "the robot's estimate of its position (x, y) in the world frame, m")
      .def_readonly("at_nest", &Observation::at_nest)
      .def_readonly("heading_rad", &Observation::heading_est_rad,
                    "its estimate of its search heading, rad, CCW from +x, in [-pi, pi]")
      .def("__repr__", [](const Observation& o) {
        std::ostringstream s;
        s << "Observation(time_s=" << o.time_s << ", position=(" << o.p_WR_est.x() << ", " << o.p_WR_est.y()
          << "), at_nest=" << (o.at_nest ? "True" : "False") << ", heading_rad=" << o.heading_est_rad << ")";
        return s.str();
      });

  py::class_<NestVisit>(m, "NestVisit", "what the robot knows when it reaches the nest")
      .def_readonly("carrying", &NestVisit::carrying, "it brings a resource (just delivered)")
      .def_readonly("neighbours", &NestVisit::neighbours, "detected neighbours of the resource when it was picked up")
      .def_property_readonly("found", [](const NestVisit& v) { return py::make_tuple(v.found_W_est.x(), v.found_W_est.y()); },
                             "recorded location (x, y) of the resource, m (with the world's error)");

  py::class_<PyContext>(m, "Context", "what a team is told when it is made for one evaluation")
      .def_property_readonly("robots", [](const PyContext& c) { return c.team.robots; })
      .def_property_readonly("arena_size_m", [](const PyContext& c) { return c.team.arena.size_m; })
      .def_property_readonly("cell_m", [](const PyContext& c) { return c.team.arena.cell_m(); })
      .def_property_readonly("nest", [](const PyContext& c) {
        const Vec2 p = c.team.arena.CellToWorld(c.team.arena.nest);
        return py::make_tuple(p.x(), p.y());
      }, "the nest's centre (x, y), m")
      .def_property_readonly("search_step_period_s", [](const PyContext& c) { return c.team.search_step_period_s; })
      .def_property_readonly("search_edge_margin_m", [](const PyContext& c) { return c.team.search_edge_margin_m; })
      .def_property_readonly("seed", [](const PyContext& c) { return c.team.seed; })
      .def("rng", &PyContext::MakeRng, py::arg("robot"),
           "robot's own stream (the one the built-in controllers draw from for that robot)");
}

}  // namespace

}  // namespace formica::python

PYBIND11_MODULE(_formica, m) {
  using namespace formica;
  using namespace formica::python;
  m.doc() = "formica's C++ core (use the package formica)";
  // Numbers are read and written in the C locale; Python leaves LC_NUMERIC at "C" and
  // sets only LC_CTYPE, which formica does not touch.
  std::setlocale(LC_NUMERIC, "C");
  if (const std::string dir = DataDirAboveModule(); !dir.empty()) SetEmbeddedDataDir(dir);
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<ga::EvaluationsFailed> failed(m, "EvaluationsFailed", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const ga::EvaluationsFailed& e) {
      failed(e.what());
    }
  });
  m.def("_in_decision", &InDecision, "True while this thread runs a Python controller's decision");
  m.attr("__version__") = FormicaVersion();
  m.attr("data_dir") = DataDir();
  BindTypes(m);
  BindRegistry(m);
  BindRun(m);
}
