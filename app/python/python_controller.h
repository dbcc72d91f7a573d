#pragma once

// A controller written in Python as the law of a ControlRun (docs/USER_GUIDE.md,
// "Controllers in Python").

#include <pybind11/pybind11.h>

#include <string>

#include "control/control_run.h"
#include "control/law.h"

namespace needlelab::python {

/// A controller written in Python: an object with step(record) -> dict of moves and,
/// optionally, reset(run). Its moves are regulated and bounded as the built-in laws' are
/// (ExternalLaw); an exception it raises, or a bad answer, stops the run with the message.
/// The run calls propose() without the GIL; it takes the GIL for the controller's step().
class PythonLaw final : public ExternalLaw {
 public:
  PythonLaw(const ControllerSettings& s, pybind11::object controller);
  ~PythonLaw() override;
  PythonLaw(const PythonLaw&) = delete;
  PythonLaw& operator=(const PythonLaw&) = delete;

  /// The run whose law this is (its history, goal and task fill the record).
  void attach(const ControlRun* run) { run_ = run; }
  [[nodiscard]] const pybind11::object& controller() const { return controller_; }
  /// Lets go of the controller (the garbage collector breaking a run ↔ controller cycle);
  /// a step after it stops the run.
  void dropController() { controller_ = pybind11::none(); }
  /// In the controller's step() now (a re-entrant run.step() is refused).
  [[nodiscard]] bool busy() const { return busy_; }
  /// The full traceback of the controller's last exception ("" if none).
  [[nodiscard]] const std::string& traceback() const { return traceback_; }

  /// Calls controller.reset(run) if it has one (with the GIL); an exception stops the run at
  /// its first step.
  void resetController(const pybind11::object& run);

 protected:
  bool propose(const LawInput& in, Eigen::Vector3d& dx, std::string& why) const override;

 private:
  /// What the controller decides from: the step's estimate, the latest measurement and the
  /// filter's covariance, the desired output and the goal, J, the inputs, the gains and the
  /// limits.
  [[nodiscard]] pybind11::dict record(const LawInput& in) const;

  pybind11::object controller_;
  ControllerSettings settings_;
  const ControlRun* run_ = nullptr;
  std::string failure_;  ///< controller.reset's exception, reported at the first step.
  mutable std::string traceback_;
  mutable bool busy_ = false;
};

}  // namespace needlelab::python
