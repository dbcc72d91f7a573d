// The needlelab Python module's compiled part (_needlelab): phantoms, the model, control
// runs and the command line, on the same core as the CLI and the window. The Python package
// (needlelab/__init__.py) adds study(), which runs the CLI's study command in process.
//
// The GIL is released around every solve, control step and command, so that Python threads
// can run several at once: a Model is immutable once made; a ControlRun serialises the calls
// of several threads on it with its own mutex. A ControlRun with a controller written in
// Python (PythonLaw) takes the GIL back for the controller's step() inside its step; the
// mutex is recursive so that the controller may read its run (run.state, run.plan, ...).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cli.h"
#include "control/control_run.h"
#include "control/estimators/model_based.h"
#include "control/plan.h"
#include "control/registry.h"
#include "control/step_fields.h"
#include "io/phantom_file.h"
#include "io/study_files.h"
#include "sim/insertion.h"
#include "sim/scene_fields.h"
#include "study/study.h"
#include "numpy_arrays.h"
#include "python_controller.h"
#include "version.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace needlelab::python {

namespace {

py::dict tipDict(const TipState& t) { return py::dict("x_mm"_a = t[0], "y_mm"_a = t[1], "slope"_a = t[2]); }

py::dict inputsDict(const Inputs& u) {
  return py::dict("x_base_mm"_a = u[0], "y_base_mm"_a = u[1], "y_template_mm"_a = u[2]);
}

double finiteArgument(const char* name, double v) {
  if (!std::isfinite(v)) throw py::value_error(std::string(name) + ": not a finite number");
  return v;
}

py::dict targetDict(const Target& t) {
  py::dict d("id"_a = t.id, "name"_a = t.name, "depth_mm"_a = t.depth_mm, "y_mm"_a = t.y_mm);
  d["slope"] = t.has_slope ? py::object(py::float_(t.slope)) : py::object(py::none());
  return d;
}

/// A target id from Python: an int within C++ int's range. Not a bool, not 1.0: pybind11's
/// cast would raise RuntimeError for those (and for 2**70); this raises NeedleLabError.
int targetIdArgument(const py::handle& v) {
  const std::string text = py::repr(v);
  if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) {
    throw std::invalid_argument("target id: " + text + " is not an integer");
  }
  int overflow = 0;
  const long long id = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow != 0 || id < std::numeric_limits<int>::min() ||
      id > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("target id: " + text + " is out of range");
  }
  return static_cast<int>(id);
}

/// A target's number field: an int or a float (NeedleLabError, not RuntimeError, otherwise).
double targetNumber(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v) ||
      !(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))) {
    throw std::invalid_argument("target: " + key + ": " + std::string(py::repr(v)) +
                                " is not a number");
  }
  return v.cast<double>();
}

Target targetFromDict(const py::dict& d) {
  Target t;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k);
    if (key == "id") {
      t.id = targetIdArgument(v);
    } else if (key == "name") {
      if (!py::isinstance<py::str>(v)) {
        throw std::invalid_argument("target: name: " + std::string(py::repr(v)) +
                                    " is not a string");
      }
      t.name = v.cast<std::string>();
    } else if (key == "depth_mm") {
      t.depth_mm = targetNumber(key, v);
    } else if (key == "y_mm") {
      t.y_mm = targetNumber(key, v);
    } else if (key == "slope") {
      t.has_slope = !v.is_none();
      if (t.has_slope) t.slope = targetNumber(key, v);
    } else {
      throw py::value_error("target: unknown key '" + key + "' (accepted: id, name, depth_mm, y_mm, slope)");
    }
  }
  if (!d.contains("id") || !d.contains("depth_mm") || !d.contains("y_mm")) {
    throw py::value_error("target: needs id, depth_mm and y_mm");
  }
  return t;
}

/// The outcome of Model.insert and Model.solve (the CLI's `insert --json` and `--shape-csv`).
struct SolveResult {
  bool converged = false;
  std::string message;
  py::dict tip, inputs, reactions, shape;
  double min_stretch = 1.0, min_stretch_x_mm = 0.0;
  bool over_compressed = false;
  int contact_points = 0, solves = 0, newton_iterations = 0, halvings = 0;
  std::vector<std::string> warnings;  ///< Where the result leaves the model's validity.
  py::dict bevel;  ///< flips, orientation at the tip, flip_x_mm, p_bevel (the CLI's --json bevel).
  py::list motion;  ///< Each moving layer's displacement (empty without motion).
  SimState state;   ///< The equilibrium, for Model.tip_jacobian.
};

/// The bevel's rotation program of Model.insert / Model.solve (the CLI's --bevel-flips,
/// --bevel-duty), checked with Python's names.
BevelRotation bevelArguments(const std::vector<double>& flips, double duty) {
  if (const std::string why = bevelFlipsProblem(flips); !why.empty()) {
    throw py::value_error("bevel_flips: " + why);
  }
  if (const std::string why = bevelDutyProblem(duty); !why.empty()) {
    throw py::value_error("bevel_duty: " + why);
  }
  return bevelProgram(flips, duty);
}

/// A moving layer's displacement as Python sees it: {layer, lateral_mm, axial_mm, force_n}
/// (force_n: a supported layer's force in N, None for prescribed motion).
py::list motionList(const std::vector<LayerShift>& shifts) {
  py::list out;
  for (const LayerShift& m : shifts) {
    py::object force = m.force_n ? py::object(py::float_(*m.force_n)) : py::object(py::none());
    out.append(py::dict("layer"_a = m.layer, "lateral_mm"_a = m.lateral_mm, "axial_mm"_a = m.axial_mm,
                        "force_n"_a = force));
  }
  return out;
}

/// A phantom and its needle-in-tissue model.
class Model {
 public:
  explicit Model(Phantom phantom) : phantom_(std::move(phantom)), model_(phantom_.scene) {}

  [[nodiscard]] const Phantom& phantom() const { return phantom_; }
  [[nodiscard]] const NeedleModel& model() const { return model_; }

  SolveResult insert(double depth_mm, double y_entry_mm, const std::vector<double>& bevel_flips,
                     double bevel_duty) const {
    checkDepth(depth_mm);
    checkLateral("y_entry_mm", y_entry_mm, y_entry_mm);
    const BevelRotation bevel = bevelArguments(bevel_flips, bevel_duty);
    Workspace ws = model_.makeWorkspace();
    Insertion ins;
    {
      py::gil_scoped_release release;
      ins = insertStraight(model_, depth_mm, y_entry_mm, ws, bevel);
    }
    return result(ins, ws);
  }

  SolveResult solve(double depth_mm, double base_y_mm, double template_y_mm, double y_entry_mm,
                    const std::vector<double>& bevel_flips, double bevel_duty) const {
    checkDepth(depth_mm);
    checkLateral("y_entry_mm", y_entry_mm, y_entry_mm);
    checkLateral("base_y_mm", base_y_mm, y_entry_mm);
    checkLateral("template_y_mm", template_y_mm, y_entry_mm);
    const BevelRotation bevel = bevelArguments(bevel_flips, bevel_duty);
    Workspace ws = model_.makeWorkspace();
    Insertion ins;
    {
      py::gil_scoped_release release;
      ins = insertThenMove(model_, depth_mm, y_entry_mm, base_y_mm, template_y_mm, ws, bevel);
    }
    return result(ins, ws);
  }

  /// J = ∂y/∂u of the tip y = [x_tip, y_tip, slope] with respect to u = [x_base, y_base,
  /// y_template] at `state`, with the rest path frozen, as the mechanics-based controllers
  /// compute it on their model (control/estimators/model_based.cpp): "central" differences
  /// of step ε from `state` (the `mech` controllers), or the "exact" linearisation of the
  /// equilibrium, its insertion column over ±ε (the `-exact` ones).
  py::array_t<double> tipJacobian(const SimState& state, const std::string& method, double epsilon_mm) const {
    finiteArgument("epsilon_mm", epsilon_mm);
    if (epsilon_mm <= 0.0) throw std::invalid_argument("epsilon_mm: must be positive");
    if (method != "central" && method != "exact") {
      throw std::invalid_argument("method: unknown method '" + method + "' (accepted: central, exact)");
    }
    if (state.dofs.size() != model_.dofCount()) {
      throw std::invalid_argument("state: not a state of this model (" + std::to_string(state.dofs.size()) +
                            " degrees of freedom, the model has " + std::to_string(model_.dofCount()) + ")");
    }
    Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
    std::string why;
    {
      py::gil_scoped_release release;
      Workspace ws = model_.makeWorkspace();
      SimState probe[2];
      if (method == "central") {
        Eigen::Vector3d column;
        for (int c = 0; c < 3 && why.empty(); ++c) {
          if (centralTipColumn(model_, state, c, epsilon_mm, ws, probe, column, why)) j.col(c) = column;
        }
      } else {
        (void)exactTipJacobian(model_, state, epsilon_mm, ws, probe[0], j, nullptr, why);
      }
    }
    if (!why.empty()) throw std::runtime_error("tip_jacobian: " + why);
    return toArray(j);
  }

 private:
  void checkDepth(double depth_mm) const {
    finiteArgument("depth_mm", depth_mm);
    const std::string why = insertionDepthProblem(phantom_.scene, depth_mm);
    if (!why.empty()) throw py::value_error("depth_mm: " + why);
  }

  /// A lateral position within the model's range, and (base, template) within the
  /// small-deflection offset from the entry (the CLI's check, named as Python names it).
  void checkLateral(const char* name, double y_mm, double y_entry_mm) const {
    std::string why = lateralPositionProblem(y_mm);
    if (why.empty()) why = lateralOffsetProblem(phantom_.scene, y_mm - y_entry_mm);
    if (!why.empty()) throw py::value_error(std::string(name) + ": " + why);
  }

  SolveResult result(const Insertion& ins, Workspace& ws) const {
    SolveResult r;
    r.converged = ins.report.converged;
    r.message = ins.report.message;
    r.tip = tipDict(model_.tip(ins.state));
    r.inputs = inputsDict(ins.state.inputs);
    const StretchSummary st = model_.stretchSummary(ins.state);
    r.min_stretch = st.min_stretch;
    r.min_stretch_x_mm = st.x_mm;
    r.over_compressed = st.over_compressed;
    r.bevel = py::dict("flips"_a = ins.state.bevel.flips, "orientation"_a = ins.state.bevel.orientation,
                       "flip_x_mm"_a = ins.state.bevel.flip_x_mm,
                       "p_bevel"_a = ins.state.bevel.flips * model_.scene().bevel.flip_cost);
    const Reactions re = model_.reactions(ins.state, ws);
    r.reactions = py::dict("base_force_n"_a = re.base_force_n, "base_moment_nmm"_a = re.base_moment_nmm,
                           "template_force_n"_a = re.template_force_n,
                           "tissue_force_n"_a = re.tissue_force_n);
    const NeedleShape sh = model_.shape(ins.state);
    r.shape = py::dict("x_mm"_a = toArray(sh.x_mm), "y_mm"_a = toArray(sh.y_mm),
                       "slope"_a = toArray(sh.slope), "rest_y_mm"_a = toArray(sh.rest_y_mm),
                       "force_n_per_mm"_a = toArray(sh.force_n_per_mm),
                       "stretch"_a = toArray(sh.stretch));
    r.contact_points = static_cast<int>(ins.state.rest_path.size());
    r.solves = ins.report.solves;
    r.newton_iterations = ins.report.newton_iterations;
    r.halvings = ins.report.halvings;
    if (r.converged) r.warnings = modelValidityWarnings(model_, ins.state);
    r.motion = motionList(model_.layerShifts(ins.state));
    r.state = ins.state;
    return r;
  }

  Phantom phantom_;
  NeedleModel model_;
};

/// A step as a dict: every field of stepRecordFields() under its key.
py::dict stepDict(const StepRecord& s) {
  py::dict d;
  for (const StepField& f : stepRecordFields()) {
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Matrix3d>) {
            d[f.key] = toArray(s.*m);
          } else if constexpr (std::is_same_v<T, StopReason>) {
            d[f.key] = stopReasonName(s.*m);
          } else {
            d[f.key] = s.*m;
          }
        },
        f.member);
  }
  // The structured fields (kStructuredStepFields): a moving tissue's displacements and a
  // predictive controller's planned tips (empty lists otherwise).
  d["motion"] = motionList(s.motion);
  py::list predicted;
  for (int k = 0; k < s.predicted.count; ++k) predicted.append(toArray(s.predicted.tips[static_cast<std::size_t>(k)]));
  d["predicted"] = predicted;
  return d;
}

/// A control run on a Model (kept alive by the run).
class PyControlRun {
 public:
  /// `controller`: a study name, or a Python controller (an object with step(record)), which
  /// runs with the Jacobian, sensor, filter and limits of the study name `jacobian`, under
  /// `label` (default: its class's name).
  PyControlRun(py::object model, const py::object& target, const std::string& task,
               const py::object& controller, const py::dict& settings, const std::string& jacobian,
               const py::object& label)
      : model_ref_(std::move(model)) {
    if (!py::isinstance<Model>(model_ref_)) throw py::type_error("ControlRun: model must be a needlelab.Model");
    const Model& m = model_ref_.cast<const Model&>();
    Target t;
    if (py::isinstance<py::dict>(target)) {
      t = targetFromDict(target.cast<py::dict>());
    } else {
      const int id = targetIdArgument(target);
      const Target* found = m.phantom().findTarget(id);
      if (!found) {
        throw py::value_error("target " + std::to_string(id) + " is not in phantom '" +
                              m.phantom().name + "'");
      }
      t = *found;
    }
    const std::optional<Task> k = taskFromName(task);
    if (!k) throw py::value_error("task: unknown task '" + task + "' (accepted: path, point)");
    const bool own = !py::isinstance<py::str>(controller);
    if (own) {
      if (!py::hasattr(controller, "step") || !PyCallable_Check(controller.attr("step").ptr())) {
        throw py::type_error("controller: " + std::string(py::repr(controller)) +
                             " is neither a controller name nor an object with step(record)");
      }
      label_ = py::str(label.is_none() ? py::type::handle_of(controller).attr("__name__") : label).cast<std::string>();
      if (label_.empty() || label_.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                     "0123456789_.+-") != std::string::npos) {
        throw py::value_error("label: '" + label_ + "' is not a name for tables and files (letters, digits, _ . + -)");
      }
    } else if (!label.is_none()) {
      throw py::value_error("label: only for a controller of your own (a built-in one is named by its name)");
    }
    ControllerSettings s = controllerByName(own ? jacobian : controller.cast<std::string>());
    if (own) s.name = label_;
    for (const auto& [key, value] : settings) {
      const std::string name = py::str(key);
      std::string why;
      if (!setControllerField(s, name, py::str(value), why)) {
        throw py::value_error("controller setting " + name + ": " + why);
      }
    }
    TargetPlan plan;
    {
      py::gil_scoped_release release;
      plan = planTarget(m.model(), t, 1.0, m.phantom().planning.entry);
    }
    std::unique_ptr<PythonLaw> law;
    if (own) {
      if (const std::string err = validateControllerSettings(s); !err.empty()) throw std::invalid_argument(err);
      law = std::make_unique<PythonLaw>(s, controller);
      law_ = law.get();
    }
    run_ = std::make_unique<ControlRun>(m.model(), std::move(plan), *k, std::move(s), nullptr, std::move(law));
    if (law_) law_->attach(run_.get());
  }

  py::dict step() {
    return stepDict(lockedWithoutGil([this] {
      refuseFromOwnController("step");
      resetControllerIfDue();
      return run_->step();
    }));
  }

  std::string runToEnd() {
    return stopReasonName(lockedWithoutGil([this] {
      refuseFromOwnController("run_to_end");
      resetControllerIfDue();
      return run_->runToEnd();
    }));
  }

  void reset() {
    locked([this] {
      refuseFromOwnController("reset");
      run_->reset();
      reset_due_ = true;
    });
  }

  ~PyControlRun() {
    // The run and its Python controller go first, while this object is whole: dropping the
    // controller may run Python code, and with it the garbage collector's traverse().
    law_ = nullptr;
    run_.reset();
  }
  PyControlRun(const PyControlRun&) = delete;
  PyControlRun& operator=(const PyControlRun&) = delete;

  /// For the garbage collector: the Python objects this run holds. A controller that keeps
  /// its run (reset(run)) makes a cycle run → controller → run, which clear() breaks.
  int traverse(visitproc visit, void* arg) const {
    Py_VISIT(model_ref_.ptr());
    if (law_) Py_VISIT(law_->controller().ptr());
    return 0;
  }
  void clear() {
    if (law_) law_->dropController();
  }

  [[nodiscard]] const ControlRun& run() const { return *run_; }
  [[nodiscard]] std::string label() const { return label_; }
  [[nodiscard]] SimState state() { return locked([this] { return run_->plantState(); }); }
  [[nodiscard]] std::string controllerTraceback() {
    return locked([this] { return law_ ? law_->traceback() : std::string(); });
  }
  [[nodiscard]] py::object pythonController() {
    return locked([this] { return law_ ? law_->controller() : py::object(py::none()); });
  }
  [[nodiscard]] bool finished() { return locked([this] { return run_->finished(); }); }
  [[nodiscard]] std::string stopReason() {
    return locked([this] { return std::string(stopReasonName(run_->stopReason())); });
  }
  [[nodiscard]] std::string message() { return locked([this] { return run_->message(); }); }

  [[nodiscard]] py::list history() {
    return locked([this] {
      py::list out;
      for (const StepRecord& s : run_->history()) out.append(stepDict(s));
      return out;
    });
  }

  [[nodiscard]] py::dict plan() {
    return locked([this] {
      const TargetPlan& p = run_->plan();
      return py::dict("target"_a = targetDict(p.target), "entry"_a = entryModeName(p.entry),
                      "y_entry_mm"_a = p.y_entry_mm, "hole_row"_a = p.hole.row,
                      "straight_error_mm"_a = p.straight_error_mm,
                      "deflection_mm"_a = p.deflection_mm, "goal"_a = tipDict(p.goal));
    });
  }

  [[nodiscard]] py::dict effort() {
    return locked([this] {
      const Effort e = run_->effort();
      return py::dict("p_base"_a = e.p_base, "p_template"_a = e.p_template,
                      "template_held"_a = e.template_held);
    });
  }

  [[nodiscard]] py::dict estimatedTip() { return locked([this] { return tipDict(run_->estimatedTip()); }); }
  [[nodiscard]] py::dict plantTip() {
    return locked([this] { return tipDict(run_->plant().model().tip(run_->plantState())); });
  }
  [[nodiscard]] py::dict plantInputs() { return locked([this] { return inputsDict(run_->plantState().inputs); }); }
  [[nodiscard]] std::string controller() {
    return locked([this] { return law_ ? label_ : controllerName(run_->settings()); });
  }
  [[nodiscard]] std::string task() { return locked([this] { return std::string(taskName(run_->task())); }); }

 private:
  /// f() under the run's mutex, without the GIL: the simulation work of a step, during which
  /// other Python threads run.
  template <class F>
  std::invoke_result_t<F> lockedWithoutGil(F f) {
    py::gil_scoped_release release;
    const std::lock_guard lock(mutex_);
    return f();
  }
  /// f() under the run's mutex, taken without the GIL (a step in another thread holds the
  /// mutex without the GIL), then with the GIL again to build Python objects.
  template <class F>
  std::invoke_result_t<F> locked(F f) {
    return lockedWithoutGil([&f] {
      py::gil_scoped_acquire acquire;
      return f();
    });
  }

  /// A Python controller's reset(run) before the run's first step and after each reset
  /// (not in the constructor: the run has no Python object yet). Under the run's mutex,
  /// without the GIL (taken here), so that another thread's step waits for the reset.
  void resetControllerIfDue() {
    if (!law_ || !reset_due_) return;
    reset_due_ = false;
    py::gil_scoped_acquire acquire;
    law_->resetController(py::cast(this));
  }
  /// The controller's step() may read its run but not step or reset it (under the mutex).
  void refuseFromOwnController(const char* what) const {
    if (law_ && law_->busy()) {
      throw std::logic_error(std::string("ControlRun.") + what + ": called from the run's own controller");
    }
  }

  py::object model_ref_;
  std::unique_ptr<ControlRun> run_;
  PythonLaw* law_ = nullptr;  ///< The run's law when the controller is Python's (owned by run_).
  std::string label_;
  bool reset_due_ = true;
  std::recursive_mutex mutex_;
};

/// The run of a Python ControlRun object, or nullptr while it is not (yet, or any more)
/// constructed (the garbage collector may visit it then).
PyControlRun* constructedRun(PyObject* self) {
  auto* inst = reinterpret_cast<py::detail::instance*>(self);
  const py::detail::value_and_holder vh = inst->get_value_and_holder(nullptr, false);
  return vh && vh.holder_constructed() ? vh.value_ptr<PyControlRun>() : nullptr;
}

/// A study of a Python controller: every target (ascending in depth, as the CLI's) × task,
/// one run at a time (the controller needs the GIL), written to `out` as the CLI's study
/// writes its files (summary.csv, summary.md, runs/).
void controllerStudy(const py::object& model, const py::object& controller, const std::vector<int>& target_ids,
                     const std::vector<std::string>& task_names, const std::string& jacobian,
                     const py::dict& settings, const py::object& label, const std::string& out) {
  if (!py::isinstance<Model>(model)) throw py::type_error("study: model must be a needlelab.Model");
  const Phantom& phantom = model.cast<const Model&>().phantom();
  StudySpec spec;
  spec.target_ids = target_ids;
  spec.tasks.clear();
  for (const std::string& t : task_names) {
    const std::optional<Task> k = taskFromName(t);
    if (!k) throw py::value_error("tasks: unknown task '" + t + "' (accepted: path, point)");
    spec.tasks.push_back(*k);
  }
  spec.controllers = {jacobian};
  validateStudySpec(phantom, spec);
  std::vector<RunResult> results;
  for (const Target& t : studyTargets(phantom, spec)) {
    for (Task task : spec.tasks) {
      auto* run = new PyControlRun(model, targetDict(t), taskName(task), controller, settings, jacobian, label);
      const py::object owner = py::cast(run, py::return_value_policy::take_ownership);
      run->runToEnd();
      results.push_back(runResultOf(run->run(), run->label()));
    }
  }
  py::gil_scoped_release release;
  writeStudy(results, out);
}

/// Points the bundled data at this module's own install: <prefix>/<python dir>/needlelab/
/// beside <prefix>/share/needlelab; a module in a build tree uses the source tree's (never
/// the running interpreter's prefix, which may hold another installed NeedleLab).
void findDataDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&findDataDirectory), &info) != 0 && info.dli_fname) {
    const std::filesystem::path installed =
        (std::filesystem::path(info.dli_fname).parent_path() / NEEDLELAB_DATA_DIR_FROM_PYTHON).lexically_normal();
    if (cli::setDataDirectory(installed.string())) return;
  }
  (void)cli::setDataDirectory(NEEDLELAB_SOURCE_DATA_DIR);
}

/// The command line in process: (status, stdout, stderr).
py::tuple runCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  int status = 0;
  {
    py::gil_scoped_release release;
    status = cli::run(args, out, err);
  }
  return py::make_tuple(status, out.str(), err.str());
}

}  // namespace

}  // namespace needlelab::python

PYBIND11_MODULE(_needlelab, m) {
  using namespace needlelab;
  using namespace needlelab::python;
  m.doc() = "NeedleLab's compiled core (use the needlelab package)";
  m.attr("__version__") = needlelabVersion();
  findDataDirectory();

  static py::exception<std::runtime_error> error(m, "NeedleLabError", PyExc_ValueError);
  // Local: other extension modules' exceptions stay theirs.
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;  // pybind11's MemoryError
    } catch (const PhantomError& e) {
      error((std::string("invalid phantom: ") + e.what()).c_str());  // as the CLI says it
    } catch (const std::exception& e) {
      error(e.what());
    }
  });

  py::class_<Phantom>(m, "Phantom", "A phantom: needle, template, bevel, tissue layers, targets, organs")
      .def_readwrite("name", &Phantom::name)
      .def_readwrite("description", &Phantom::description)
      .def_property(
          "targets",
          [](const Phantom& p) {
            py::list l;
            for (const Target& t : p.targets) l.append(targetDict(t));
            return l;
          },
          [](Phantom& p, const py::list& l) {
            std::vector<Target> targets;
            for (const auto& item : l) {
              if (!py::isinstance<py::dict>(item)) {
                throw std::invalid_argument("targets: " + std::string(py::repr(item)) +
                                            " is not a dict");
              }
              targets.push_back(targetFromDict(item.cast<py::dict>()));
            }
            if (const std::string why = validateTargets(p.scene, targets); !why.empty()) {
              throw py::value_error(why);
            }
            p.targets = std::move(targets);
          },
          "the biopsy targets, as dicts (id, name, depth_mm, y_mm, slope); assigning validates")
      .def_property_readonly("layers",
                             [](const Phantom& p) {
                               py::list l;
                               for (const Layer& y : p.scene.tissue.layers) {
                                 py::dict d;
                                 for (const RecordField<Layer>& f : layerFields()) {
                                   std::visit([&](auto member) { d[f.key] = y.*member; }, f.member);
                                 }
                                 l.append(d);
                               }
                               return l;
                             })
      .def_property_readonly("needle_length_mm", [](const Phantom& p) { return p.scene.needle.length_mm; })
      .def("__eq__", [](const Phantom& a, const Phantom& b) { return a == b; })
      .def("__repr__", [](const Phantom& p) {
        return "<needlelab.Phantom '" + p.name + "': " + std::to_string(p.scene.tissue.layers.size()) +
               " layers, " + std::to_string(p.targets.size()) + " targets>";
      });

  m.def("load_phantom", [](const std::string& path) { return loadPhantom(path); }, "path"_a,
        "Reads a phantom JSON file (phantoms/README.md); raises NeedleLabError naming the file and field");
  m.def("save_phantom", [](const Phantom& p, const std::string& path) { savePhantom(p, path); },
        "phantom"_a, "path"_a, "Writes a phantom file atomically (a failed save leaves the old file)");
  m.def("default_phantom", &cli::defaultPhantom, "The bundled prostate phantom's path");
  m.def(
      "step_fields",
      [] {
        py::list out;
        for (const StepField& f : stepRecordFields()) {
          out.append(py::dict("key"_a = f.key, "label"_a = f.label, "unit"_a = f.unit,
                              "help"_a = f.help));
        }
        return out;
      },
      "The fields of a step of ControlRun.history, in order: key, label, unit, help");
  m.def(
      "layer_fields",
      [] {
        py::list out;
        for (const RecordField<Layer>& f : layerFields()) {
          out.append(py::dict("key"_a = f.key, "label"_a = f.label, "unit"_a = f.unit,
                              "help"_a = f.help));
        }
        return out;
      },
      "The fields of a layer of Phantom.layers, in order: key, label, unit, help");
  m.def("_run_cli", &runCli, "args"_a, "The command line in process: (status, stdout, stderr)");

  py::class_<SolveResult>(m, "SolveResult", "The outcome of Model.insert / Model.solve")
      .def_readonly("converged", &SolveResult::converged)
      .def_readonly("message", &SolveResult::message, "why it failed; empty on success")
      .def_readonly("tip", &SolveResult::tip, "dict x_mm, y_mm, slope")
      .def_readonly("inputs", &SolveResult::inputs, "dict x_base_mm, y_base_mm, y_template_mm")
      .def_readonly("reactions", &SolveResult::reactions)
      .def_readonly("shape", &SolveResult::shape,
                    "dict of arrays at the nodes: x_mm, y_mm, slope, rest_y_mm (NaN where no tissue is cut), "
                    "force_n_per_mm, stretch")
      .def_readonly("min_stretch", &SolveResult::min_stretch)
      .def_readonly("min_stretch_x_mm", &SolveResult::min_stretch_x_mm)
      .def_readonly("over_compressed", &SolveResult::over_compressed)
      .def_readonly("contact_points", &SolveResult::contact_points)
      .def_readonly("solves", &SolveResult::solves)
      .def_readonly("newton_iterations", &SolveResult::newton_iterations)
      .def_readonly("halvings", &SolveResult::halvings)
      .def_readonly("bevel", &SolveResult::bevel,
                    "dict flips, orientation (+1 as in the phantom, -1 turned: at the tip), "
                    "flip_x_mm (tip x at each flip)")
      .def_readonly("motion", &SolveResult::motion,
                    "list of dict {layer, lateral_mm, axial_mm, force_n}: each moving layer's "
                    "displacement and, for a supported layer (support_n_per_mm), the needle's "
                    "force on it in N (None for prescribed motion); the phantom's motion "
                    "entries, empty without motion")
      .def_readonly("state", &SolveResult::state, "the equilibrium as a State (for Model.tip_jacobian)")
      .def_readonly("warnings", &SolveResult::warnings,
                    "list of str: where the result leaves the small-deflection model (the CLI's "
                    "--json warnings)")
      .def("__repr__", [](const SolveResult& r) {
        std::ostringstream s;
        s << "<needlelab.SolveResult " << (r.converged ? "converged" : "NOT converged") << ", tip y "
          << py::str(r.tip["y_mm"]).cast<std::string>() << " mm>";
        return s.str();
      });

  py::class_<SimState>(m, "State", "A needle-in-tissue state (inputs, needle, tissue memory), for Model.tip_jacobian")
      .def_property_readonly("inputs", [](const SimState& s) { return inputsDict(s.inputs); })
      .def_property_readonly("contact_points", [](const SimState& s) { return static_cast<int>(s.rest_path.size()); })
      .def("__repr__", [](const SimState& s) {
        std::ostringstream o;
        o << "<needlelab.State x_base " << s.inputs[0] << " mm, y_base " << s.inputs[1] << " mm, y_template "
          << s.inputs[2] << " mm>";
        return o.str();
      });

  py::class_<Model>(m, "Model", "A phantom's needle-in-tissue model")
      .def(py::init<Phantom>(), "phantom"_a)
      .def_property_readonly("phantom", &Model::phantom, py::return_value_policy::copy,
                             "a copy of the model's phantom (the model does not change)")
      .def("insert", &Model::insert, "depth_mm"_a, "y_entry_mm"_a = 0.0,
           "bevel_flips"_a = std::vector<double>{}, "bevel_duty"_a = 0.0,
           "Straight insertion from the skin to depth_mm, base and template at y_entry_mm; the "
           "bevel turns by 180° at the tip depths bevel_flips, and a fraction bevel_duty of the "
           "contact points is placed turned")
      .def("solve", &Model::solve, "depth_mm"_a, "base_y_mm"_a, "template_y_mm"_a, "y_entry_mm"_a = 0.0,
           "bevel_flips"_a = std::vector<double>{}, "bevel_duty"_a = 0.0,
           "The straight insertion (bevel as in insert), then base and template moved laterally")
      .def("tip_jacobian", &Model::tipJacobian, "state"_a, "method"_a = "central", "epsilon_mm"_a = 1e-3,
           "J = d[x_tip, y_tip, slope]/d[x_base, y_base, y_template] at a State (ControlRun.state, "
           "SolveResult.state), rest path frozen, as a 3x3 array: method 'central' (differences of step "
           "epsilon_mm, the mech controllers') or 'exact' (the linearised equilibrium, mech-exact's)");

  m.def("_controller_study", &controllerStudy, "model"_a, "controller"_a, "targets"_a, "tasks"_a, "jacobian"_a,
        "settings"_a, "label"_a, "out"_a, "study() of a Python controller (use needlelab.study)");

  py::class_<PyControlRun>(m, "ControlRun", "One controlled insertion toward a target",
                           py::custom_type_setup([](PyHeapTypeObject* heap_type) {
                             // Garbage-collected: a Python controller may hold its run.
                             PyTypeObject* type = &heap_type->ht_type;
                             type->tp_flags |= Py_TPFLAGS_HAVE_GC;
                             type->tp_traverse = [](PyObject* self, visitproc visit, void* arg) {
                               Py_VISIT(Py_TYPE(self));
                               const PyControlRun* run = constructedRun(self);
                               return run ? run->traverse(visit, arg) : 0;
                             };
                             type->tp_clear = [](PyObject* self) {
                               if (PyControlRun* run = constructedRun(self)) run->clear();
                               return 0;
                             };
                           }))
      .def(py::init<py::object, py::object, std::string, py::object, py::dict, std::string, py::object>(),
           "model"_a, "target"_a, "task"_a = "path", "controller"_a = "data", "settings"_a = py::dict(),
           "jacobian"_a = "mech", "label"_a = py::none(),
           "target: an id of the model's phantom or a dict (id, depth_mm, y_mm); task: path or point; "
           "controller: a study name (data, data-raw, mech+50, mpc-50, ...) or a controller of your own, an "
           "object with step(record) -> {'insert': mm, 'base': mm, 'template': mm} and optionally reset(run) "
           "(docs/USER_GUIDE.md, Controllers in Python), which runs with the Jacobian, sensor, filter, limits and stop tests of the study "
           "name `jacobian` and is named `label` (default: its class's name); settings: controller keys as in "
           "the session file (like the CLI's --set)")
      .def("step", &PyControlRun::step, "One control step; returns its record")
      .def("run_to_end", &PyControlRun::runToEnd, "Steps until finished; returns the stop reason")
      .def("reset", &PyControlRun::reset)
      .def_property_readonly("finished", &PyControlRun::finished)
      .def_property_readonly("stop_reason", &PyControlRun::stopReason)
      .def_property_readonly("message", &PyControlRun::message)
      .def_property_readonly("history", &PyControlRun::history, "the step records so far")
      .def_property_readonly("plan", &PyControlRun::plan)
      .def_property_readonly("effort", &PyControlRun::effort,
                             "P of base and template, % (MODEL.md §8); template_held false: the "
                             "template never held the needle and p_template is 0")
      .def_property_readonly("estimated_tip", &PyControlRun::estimatedTip)
      .def_property_readonly("tip", &PyControlRun::plantTip, "the plant's true tip")
      .def_property_readonly("inputs", &PyControlRun::plantInputs)
      .def_property_readonly("controller", &PyControlRun::controller,
                             "the study name, or a Python controller's label")
      .def_property_readonly("python_controller", &PyControlRun::pythonController,
                             "the Python controller object (None for a built-in one)")
      .def_property_readonly("controller_traceback", &PyControlRun::controllerTraceback,
                             "the full traceback of the Python controller's last exception ('' if none)")
      .def_property_readonly("state", &PyControlRun::state,
                             "a copy of the plant's state (for Model.tip_jacobian); in a controller's step(), "
                             "the state before this step's move")
      .def_property_readonly("task", &PyControlRun::task);
}
