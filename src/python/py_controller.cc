#include "python/py_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "core/error.h"
#include "core/io.h"

namespace formica::python {

namespace {

std::string TypeName(py::handle h) { return py::str(py::type::handle_of(h).attr("__qualname__")).cast<std::string>(); }

// What a method of the class gave that cannot be used, or raised: a C++ exception the
// evaluation turns into its failure (and the calling Python function into an exception).
[[noreturn]] void Fail(const std::string& where, const std::string& what) { throw std::runtime_error(where + what); }

bool ToBool(py::handle r, const std::string& where, const char* method) {
  if (py::isinstance<py::bool_>(r)) return r.cast<bool>();
  if (TypeName(r) == "bool_") return PyObject_IsTrue(r.ptr()) == 1;  // numpy.bool_
  Fail(where, std::string(method) + " returned " + TypeName(r) + ", not a bool");
}

double ToNumber(py::handle r, const std::string& where, const std::string& what) {
  if (py::isinstance<py::bool_>(r) || py::isinstance<py::str>(r) || PyNumber_Check(r.ptr()) != 1) {
    Fail(where, what + " is " + TypeName(r) + ", not a number");
  }
  return py::reinterpret_borrow<py::object>(r).cast<double>();
}

py::object Attr(py::handle r, const char* name, const std::string& where, const std::string& what) {
  if (!py::hasattr(r, name)) Fail(where, what + " (" + TypeName(r) + ") has no '" + name + "'");
  return r.attr(name);
}

thread_local int decision_depth = 0;

// Marks this thread as running a controller's Python code while it lives (with the GIL held).
struct InPython {
  py::gil_scoped_acquire gil;
  InPython() { ++decision_depth; }
  ~InPython() { --decision_depth; }
  InPython(const InPython&) = delete;
  InPython& operator=(const InPython&) = delete;
};

}  // namespace

bool InDecision() { return decision_depth > 0; }

Rng PyContext::MakeRng(int robot) const {
  if (robot < 0 || robot >= team.robots) {
    throw py::index_error("rng(" + std::to_string(robot) + "): robots are numbered 0.." + std::to_string(team.robots - 1));
  }
  return Rng(DeriveSeed(team.seed, StreamTag::kController, static_cast<std::uint64_t>(robot)));
}

namespace {

/// One evaluation's team: the instance of the class, called under the GIL.
class PyTeam final : public TeamController {
 public:
  PyTeam(py::object self, std::string id, bool private_search, int robots)
      : self_(std::move(self)), id_(std::move(id)), private_search_(private_search),
        streams_(static_cast<std::size_t>(robots)) {}
  ~PyTeam() override {
    py::gil_scoped_acquire gil;
    self_ = py::object();
    streams_.clear();
  }
  PyTeam(const PyTeam&) = delete;
  PyTeam& operator=(const PyTeam&) = delete;

  Trip Begin(int robot, const Observation& obs) override {
    return Call("begin", robot, obs, [&](const std::string& w) { return ToTrip(self_.attr("begin")(robot, obs), robot, w, "begin"); });
  }
  bool GiveUpTravel(int robot, const Observation& obs) override {
    return Call("give_up_travel", robot, obs,
                [&](const std::string& w) { return ToBool(self_.attr("give_up_travel")(robot, obs), w, "give_up_travel"); });
  }
  void TravelGaveUp(int robot, const Observation& obs) override {
    Call("travel_gave_up", robot, obs, [&](const std::string&) { self_.attr("travel_gave_up")(robot, obs); return 0; });
  }
  void Arrived(int robot, const Observation& obs) override {
    Call("arrived", robot, obs, [&](const std::string&) { self_.attr("arrived")(robot, obs); return 0; });
  }
  SearchAction SearchStep(int robot, const Observation& obs) override {
    return Call("search_step", robot, obs, [&](const std::string& w) { return ToAction(self_.attr("search_step")(robot, obs), w); });
  }
  bool PrivateSearch() const override { return private_search_; }
  void PickedUp(int robot, const Observation& obs, int neighbours) override {
    Call("picked_up", robot, obs, [&](const std::string&) { self_.attr("picked_up")(robot, obs, neighbours); return 0; });
  }
  Trip AtNest(int robot, const Observation& obs, const NestVisit& visit) override {
    return Call("at_nest", robot, obs, [&](const std::string& w) { return ToTrip(self_.attr("at_nest")(robot, obs, visit), robot, w, "at_nest"); });
  }
  void AppendMetrics(Metrics& metrics) const override {
    InPython in;
    const std::string where = "controller '" + id_ + "': metrics(): ";
    try {
      const py::object r = self_.attr("metrics")();
      if (r.is_none()) return;
      if (!py::isinstance<py::dict>(r)) Fail(where, "returned " + TypeName(r) + ", not a dict of name: number");
      for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(r)) {
        if (!py::isinstance<py::str>(k)) Fail(where, "a key is " + TypeName(k) + ", not a str");
        const std::string name = k.cast<std::string>();
        metrics.push_back({name, ToNumber(v, where, "the value of '" + name + "'")});
      }
    } catch (py::error_already_set& e) {
      Fail(where, std::string("raised ") + e.what());
    }
  }
  std::string TraceState(int robot) const override {
    InPython in;
    try {
      const py::object r = self_.attr("trace_state")(robot);
      if (r.is_none()) return {};
      if (!py::isinstance<py::str>(r)) Fail("controller '" + id_ + "': ", "trace_state returned " + TypeName(r) + ", not a str");
      return r.cast<std::string>();
    } catch (py::error_already_set& e) {
      Fail("controller '" + id_ + "': robot " + std::to_string(robot) + ": ", std::string("trace_state raised ") + e.what());
    }
  }

 private:
  // Runs `f` under the GIL; what it raises or returns wrong names the robot, the time
  // and the method.
  template <typename F>
  std::invoke_result_t<F&, const std::string&> Call(const char* method, int robot, const Observation& obs, F&& f) const {
    InPython in;
    const std::string where = "robot " + std::to_string(robot) + " at t = " + FormatDouble(obs.time_s) + " s: ";
    try {
      return f(where);
    } catch (py::error_already_set& e) {
      Fail(where, std::string(method) + " raised " + e.what());
    } catch (const py::cast_error& e) {
      Fail(where, std::string(method) + ": " + e.what());
    }
  }

  Trip ToTrip(py::handle r, int robot, const std::string& where, const char* method) {
    const std::string what = std::string(method) + "'s trip";
    if (r.is_none()) Fail(where, std::string(method) + " returned None, not a formica.Trip");
    const std::string kind = py::str(Attr(r, "kind", where, what)).cast<std::string>();
    Trip t;
    if (kind == "uninformed") t.kind = TripKind::kUninformed;
    else if (kind == "pheromone") t.kind = TripKind::kPheromone;
    else if (kind == "site_fidelity") t.kind = TripKind::kSiteFidelity;
    else Fail(where, what + ": kind '" + kind + "' is none of uninformed, pheromone, site_fidelity");
    const py::object target = Attr(r, "target", where, what);
    if (!py::isinstance<py::sequence>(target) || py::len(target) != 2) {
      Fail(where, what + ": target is " + TypeName(target) + ", not (x, y) in metres");
    }
    const py::sequence xy = py::reinterpret_borrow<py::sequence>(target);
    t.target_W = Vec2(ToNumber(xy[0], where, what + ": target x"), ToNumber(xy[1], where, what + ": target y"));
    const py::object give_up = Attr(r, "give_up", where, what);
    auto& stream = streams_[static_cast<std::size_t>(robot)];
    if (give_up.is_none()) {
      t.give_up.rule = TravelGiveUp::Rule::kAsk;
    } else if (py::isinstance<py::str>(give_up) && give_up.cast<std::string>() == "never") {
      t.give_up.rule = TravelGiveUp::Rule::kNever;
    } else {
      const double chance = ToNumber(give_up, where, what + ": give_up (None, 'never' or a chance per travel step)");
      if (!(chance >= 0 && chance <= 1)) Fail(where, what + ": give_up chance " + FormatDouble(chance) + " is not in [0, 1]");
      const py::object rng = Attr(r, "rng", where, what);
      if (!py::isinstance<Rng>(rng)) Fail(where, what + ": a give_up chance needs rng, the robot's formica.Rng (got " + TypeName(rng) + ")");
      t.give_up = {TravelGiveUp::Rule::kChance, chance, rng.cast<Rng*>()};
      stream = rng;  // the world draws from it while the trip lasts
    }
    return t;
  }

  SearchAction ToAction(py::handle r, const std::string& where) const {
    const std::string what = "search_step's action";
    if (r.is_none()) Fail(where, "search_step returned None, not a formica.SearchAction");
    SearchAction a;
    a.give_up = ToBool(Attr(r, "give_up", where, what), where, "search_step's give_up");
    const py::object turn = Attr(r, "turn_rad", where, what);
    a.turn = !turn.is_none();
    if (a.turn) a.turn_rad = ToNumber(turn, where, what + ": turn_rad");
    if (a.turn && !std::isfinite(a.turn_rad)) Fail(where, what + ": turn_rad " + FormatDouble(a.turn_rad) + " is not finite");
    a.move = ToBool(Attr(r, "move", where, what), where, "search_step's move");
    return a;
  }

  py::object self_;
  std::string id_;
  bool private_search_;
  std::vector<py::object> streams_;  // per robot: the Rng a kChance trip draws from
};

}  // namespace

PyControllerPlugin::PyControllerPlugin(py::object cls) : cls_(std::move(cls)) {
  const std::string name = py::str(cls_.attr("__module__")).cast<std::string>() + "." +
                           py::str(cls_.attr("__qualname__")).cast<std::string>();
  origin_ = "python: " + name;
  auto bad = [&](const std::string& field, const std::string& why) { return ConfigError(name, field, why); };
  auto text = [&](const char* attr, bool required) -> std::string {
    py::object v = py::none();
    if (py::hasattr(cls_, attr)) v = cls_.attr(attr);
    if (v.is_none()) {
      if (required) throw bad(attr, "missing: a controller class sets " + std::string(attr) + " = '...'");
      return {};
    }
    if (!py::isinstance<py::str>(v)) throw bad(attr, "is " + TypeName(v) + ", not a str");
    return v.cast<std::string>();
  };
  id_ = text("id", true);
  description_ = text("description", false);
  if (py::hasattr(cls_, "private_search")) {
    const py::object v = cls_.attr("private_search");
    if (!py::isinstance<py::bool_>(v)) throw bad("private_search", "is " + TypeName(v) + ", not a bool");
    private_search_ = v.cast<bool>();
  }
  const py::object params = py::hasattr(cls_, "parameters") ? cls_.attr("parameters") : py::list();
  if (!py::isinstance<py::sequence>(params) || py::isinstance<py::str>(params)) {
    throw bad("parameters", "is " + TypeName(params) + ", not a list of formica.Parameter");
  }
  int k = 0;
  for (const py::handle p : params) {
    const std::string field = "parameters[" + std::to_string(k++) + "]";
    for (const char* a : {"name", "symbol", "unit", "description", "initial"}) {
      if (!py::hasattr(p, a)) throw bad(field, TypeName(p) + " has no '" + a + "': declare it with formica.Parameter");
    }
    ParameterSpec s;
    s.name = py::str(p.attr("name")).cast<std::string>();
    s.symbol = py::str(p.attr("symbol")).cast<std::string>();
    s.unit = py::str(p.attr("unit")).cast<std::string>();
    s.description = py::str(p.attr("description")).cast<std::string>();
    const py::tuple init = p.attr("initial").cast<py::tuple>();
    const std::string kind = init.size() > 0 ? py::str(init[0]).cast<std::string>() : "";
    try {
      if (kind == "uniform" && init.size() == 3) {
        s.initial = InitialDistribution::Uniform(init[1].cast<double>(), init[2].cast<double>());
      } else if (kind == "exponential" && init.size() == 2) {
        s.initial = InitialDistribution::Exponential(init[1].cast<double>());
      } else {
        throw bad(field, "initial must be ('uniform', low, high) or ('exponential', rate)");
      }
    } catch (const py::cast_error&) {
      throw bad(field, "initial's bounds are not numbers");
    }
    parameters_.push_back(std::move(s));
  }
}

PyControllerPlugin::~PyControllerPlugin() {
  if (!Py_IsInitialized()) {
    cls_.release();  // the interpreter is gone: nothing to give back
    return;
  }
  py::gil_scoped_acquire gil;
  cls_ = py::object();
}

void PyControllerPlugin::Replace(PyControllerPlugin&& other) {
  auto same = [](const ParameterSpec& a, const ParameterSpec& b) {
    return a.name == b.name && a.symbol == b.symbol && a.unit == b.unit && a.initial.kind == b.initial.kind &&
           a.initial.a == b.initial.a && a.initial.b == b.initial.b;
  };
  bool equal = parameters_.size() == other.parameters_.size();
  for (std::size_t i = 0; equal && i < parameters_.size(); ++i) equal = same(parameters_[i], other.parameters_[i]);
  if (!equal) {
    throw ConfigError(other.origin_.substr(8), "parameters",
                      "controller '" + id_ + "' is registered already (" + origin_ +
                          ") with other parameters; worlds loaded with it refer to those: give the new class another id, "
                          "or restart Python");
  }
  std::swap(cls_, other.cls_);
  description_ = other.description_;
  origin_ = other.origin_;
  private_search_ = other.private_search_;
}

std::unique_ptr<TeamController> PyControllerPlugin::MakeTeam(const Genome& genome, const TeamContext& context) const {
  InPython in;
  try {
    py::dict params;
    for (std::size_t i = 0; i < parameters_.size(); ++i) params[py::str(parameters_[i].name)] = genome.values.at(i);
    py::object self = cls_(params, PyContext{context});
    return std::make_unique<PyTeam>(std::move(self), id_, private_search_, context.robots);
  } catch (py::error_already_set& e) {
    Fail("", "making the team (" + origin_.substr(8) + "(params, context)) raised " + std::string(e.what()));
  }
}

}  // namespace formica::python
