#pragma once
/// @file
/// The Python module's parts (src/python): the registry every call uses, and the
/// functions that bind each group of calls.

#include <streambuf>
#include <string>

#include <pybind11/pybind11.h>

#include "core/registry.h"

namespace formica::python {

namespace py = pybind11;

/// The module's registry: the built-ins, the plug-in libraries loaded (load_plugin) and
/// the Python controllers registered (register_controller). It lives as long as the
/// process (worlds loaded with it point into it).
Registry& TheRegistry();

/// formica.controllers(), engines(), layouts(), world_keys(), load_plugin(), register_controller().
void BindRegistry(py::module_& m);

/// load_world(), evaluate(), evolve(), compare(), run_trace(), read_trace().
void BindRun(py::module_& m);

/// One call of a formica function from Python. Made with the GIL held; it refuses a call
/// from inside a Python controller's decision (its evaluation holds the engines' state).
/// While it lives, formica's own stdout (app::Out(), where the CLI prints its summaries)
/// is silenced; when it ends, the --out folders the call locked are unlocked again (the CLI
/// holds them until it exits, a Python session only for the call). For the call, numbers are
/// read and written in the C locale whatever Python's `locale.setlocale` set (LC_NUMERIC is
/// restored after). Calls from several
/// Python threads are run one at a time by the package (formica/__init__.py).
class QuietCall {
 public:
  QuietCall();
  ~QuietCall();
  QuietCall(const QuietCall&) = delete;
  QuietCall& operator=(const QuietCall&) = delete;

 private:
  std::streambuf* saved_;
  std::size_t locked_;
  std::string numeric_;  // LC_NUMERIC before the call
};

}  // namespace formica::python
