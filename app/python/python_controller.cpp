#include "python_controller.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include "numpy_arrays.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace needlelab::python {

namespace {

/// A Python exception as one line for a stop message: "ValueError: boom (ctl.py:12 in step)",
/// the innermost frame's place in parentheses; the whole traceback in `traceback_text`.
std::string pythonErrorMessage(const py::error_already_set& e, std::string& traceback_text) {
  try {
    const py::module_ tb = py::module_::import("traceback");
    std::string text;
    for (const auto& line : py::list(tb.attr("format_exception_only")(e.type(), e.value()))) text += py::str(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (e.trace()) {
      const py::list frames = tb.attr("extract_tb")(e.trace());
      if (!frames.empty()) {
        const py::handle f = frames[frames.size() - 1];
        text += " (" + std::filesystem::path(py::str(f.attr("filename")).cast<std::string>()).filename().string() +
                ":" + py::str(f.attr("lineno")).cast<std::string>() + " in " +
                py::str(f.attr("name")).cast<std::string>() + ")";
      }
    }
    traceback_text.clear();
    for (const auto& line : py::list(tb.attr("format_exception")(e.type(), e.value(), e.trace()))) {
      traceback_text += py::str(line);
    }
    return text;
  } catch (const py::error_already_set&) {
    traceback_text = e.what();
    return e.what();
  }
}

/// The move keys a Python controller's step() returns, in the order of Inputs.
constexpr const char* kMoveKeys[] = {"insert", "base", "template"};

/// A Python controller's answer as the move of the inputs: a dict of some of kMoveKeys (mm,
/// finite numbers; a missing key is 0). False with `why` naming the bad key or value.
bool movesFromPython(const py::handle& result, Eigen::Vector3d& dx, std::string& why) {
  dx.setZero();
  if (!py::isinstance<py::dict>(result)) {
    why = "controller.step returned " + std::string(py::repr(result)) +
          ", not a dict of moves in mm (keys insert, base, template)";
    return false;
  }
  for (const auto& [k, v] : result.cast<py::dict>()) {
    const std::string key = py::isinstance<py::str>(k) ? k.cast<std::string>() : std::string(py::repr(k));
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (key == kMoveKeys[a]) axis = a;
    }
    if (axis < 0) {
      why = "controller.step returned an unknown key '" + key + "' (accepted: insert, base, template)";
      return false;
    }
    const double d = py::isinstance<py::bool_>(v) ? -1.0 : PyFloat_AsDouble(v.ptr());
    if (py::isinstance<py::bool_>(v) || (d == -1.0 && PyErr_Occurred())) {
      PyErr_Clear();
      why = "controller.step returned '" + key + "': " + std::string(py::repr(v)) + ", not a number (mm)";
      return false;
    }
    if (!std::isfinite(d)) {
      why = "controller.step returned '" + key + "': " + std::string(py::repr(v)) + ", not a finite number";
      return false;
    }
    dx[axis] = d;
  }
  return true;
}

}  // namespace

PythonLaw::PythonLaw(const ControllerSettings& s, py::object controller)
    : ExternalLaw(s), controller_(std::move(controller)), settings_(s) {}

PythonLaw::~PythonLaw() {
  py::gil_scoped_acquire acquire;  // the controller's reference is dropped with the GIL
  controller_ = py::object();
}

void PythonLaw::resetController(const py::object& run) {
  failure_.clear();
  traceback_.clear();
  if (!py::hasattr(controller_, "reset")) return;
  try {
    controller_.attr("reset")(run);
  } catch (const py::error_already_set& e) {
    failure_ = "controller.reset: " + pythonErrorMessage(e, traceback_);
  }
}

bool PythonLaw::propose(const LawInput& in, Eigen::Vector3d& dx, std::string& why) const {
  py::gil_scoped_acquire acquire;
  if (!failure_.empty()) {
    why = failure_;
    return false;
  }
  // The controller's step, marked busy so that it cannot step its own run.
  busy_ = true;
  struct Idle {
    bool& busy;
    ~Idle() { busy = false; }
  } idle{busy_};
  try {
    const py::object result = controller_.attr("step")(record(in));
    return movesFromPython(result, dx, why);
  } catch (const py::error_already_set& e) {
    why = "controller.step: " + pythonErrorMessage(e, traceback_);
  } catch (const std::exception& e) {
    why = std::string("controller.step: ") + e.what();
  }
  return false;
}

py::dict PythonLaw::record(const LawInput& in) const {
  const std::vector<StepRecord>& h = run_->history();
  const StepRecord& now = h.back();  // this step, as far as the run has filled it
  const StepRecord& last = h.size() >= 2 ? h[h.size() - 2] : run_->startRecord();
  const ControllerSettings& s = settings_;
  py::dict limits("regulate"_a = s.regulate, "regulation_bound_mm"_a = s.regulation_bound_mm,
                  "max_insertion_step_mm"_a = s.max_insertion_step_mm,
                  "lateral_limit_mm"_a = s.lateral_limit_mm, "base_budget_mm"_a = s.base_budget_mm,
                  "template_budget_mm"_a = s.template_budget_mm, "condition_bound"_a = s.condition_bound,
                  "goal_tolerance_mm"_a = s.goal_tolerance_mm, "max_steps"_a = s.max_steps,
                  "safety_min_stretch"_a = s.safety_min_stretch, "max_overshoot_mm"_a = s.max_overshoot_mm,
                  "inputs"_a = s.inputs);
  return py::dict("step"_a = in.step, "task"_a = taskName(run_->task()),
                  "estimate"_a = toArray(Eigen::Vector3d(in.tip ? *in.tip : now.y)),
                  "measured"_a = last.measured,
                  "measurement"_a = last.measured ? py::object(toArray(Eigen::Vector3d(last.y_meas))) : py::none(),
                  "covariance"_a = toArray(last.filter_covariance),
                  "desired"_a = toArray(Eigen::Vector3d(now.y_desired)), "error"_a = toArray(in.error),
                  "goal"_a = toArray(Eigen::Vector3d(run_->goal())), "goal_base_x_mm"_a = in.goal_base_x_mm,
                  "jacobian"_a = toArray(in.jacobian), "inputs"_a = toArray(Eigen::Vector3d(in.inputs)),
                  "start_inputs"_a = toArray(Eigen::Vector3d(in.start_inputs)),
                  "min_stretch"_a = last.min_stretch, "kp"_a = toArray(s.kp), "limits"_a = limits);
}

}  // namespace needlelab::python
