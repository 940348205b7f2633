#pragma once
/// @file
/// Controllers written in Python (docs/python.md, "A controller in Python"): a class
/// deriving from formica.Controller, registered with formica.register_controller, runs
/// in every engine and in evolve as a C++ plug-in does. The bridge holds the class; each
/// evaluation makes one instance (the team) and calls its methods for the decisions.
///
/// Threads: every call into Python holds the GIL, which the evaluating functions give up
/// while the engines run, so an evaluation on N threads runs the engines' C++ in parallel
/// and the Python decisions one at a time. Results are the same for any thread count
/// provided the controller keeps its state on its instance and draws only from the
/// streams its context gives (context.rng(robot)); what it shares between instances
/// (globals, class attributes, Python's `random`) is outside that promise.

#include <memory>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "core/plugin.h"

namespace formica::python {

namespace py = pybind11;

/// True on a thread that is running a Python controller's code now (a decision, its
/// constructor, its metrics).
bool InDecision();

/// What a Python controller's instance is made with besides its parameters.
struct PyContext {
  TeamContext team;
  /// The controller stream of `robot`: the same seed the built-in controllers derive
  /// (DeriveSeed(seed, kController, robot)), so a port draws what the original draws.
  Rng MakeRng(int robot) const;
};

/// The registered plug-in for one Python class.
class PyControllerPlugin final : public ControllerPlugin {
 public:
  /// Reads the class's id, description, parameters (formica.Parameter each) and
  /// private_search; throws ConfigError naming the class and the attribute at fault.
  explicit PyControllerPlugin(py::object cls);
  ~PyControllerPlugin() override;
  std::string id() const override { return id_; }
  std::string description() const override { return description_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  std::unique_ptr<TeamController> MakeTeam(const Genome& genome, const TeamContext& context) const override;

  /// Where it came from, as the registry records it ("python: module.Class").
  const std::string& origin() const { return origin_; }
  /// Takes `other`'s class in place of this one's (a class registered again, e.g. a
  /// notebook cell run twice): the parameters must be the same, in the same order,
  /// since worlds already loaded refer to them. Throws ConfigError otherwise.
  void Replace(PyControllerPlugin&& other);

 private:
  py::object cls_;
  std::string id_, description_, origin_;
  std::vector<ParameterSpec> parameters_;
  bool private_search_ = false;
};

}  // namespace formica::python
