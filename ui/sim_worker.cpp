#include "sim_worker.h"

#include <QTimer>
#include <algorithm>

#include "core_words.h"
#include "sim/insertion.h"

namespace needlelab::ui {

SimWorker::SimWorker() {
  qRegisterMetaType<SimSnapshot>();
  qRegisterMetaType<Phantom>();
  qRegisterMetaType<Task>();
  qRegisterMetaType<ControllerSettings>();
}

SimWorker::~SimWorker() = default;

void SimWorker::configure(const Phantom& phantom, int target_id, Task task,
                          const ControllerSettings& settings) {
  if (!timer_) {
    timer_ = new QTimer(this);
    timer_->setSingleShot(true);
    connect(timer_, &QTimer::timeout, this, &SimWorker::tick);
  }
  running_ = false;
  timer_->stop();
  ++generation_;
  run_.reset();
  try {
    // Only what changed is made again: the model of a new scene, the checks of a new
    // phantom, the plan of a new phantom or target.
    const bool same_scene = plant_ && phantom.scene == phantom_.scene;
    const bool same_phantom = same_scene && phantom == phantom_;
    if (!same_scene) {
      plan_.reset();
      plant_ = std::make_unique<NeedleModel>(phantom.scene);
      ++model_builds_;
    }
    if (!same_phantom) {
      plan_.reset();
      // Entry, hole and warnings of every target from one nominal insertion.
      target_checks_ = checkTargets(phantom, *plant_, organ_margin_mm_);
      ++target_checks_made_;
      phantom_ = phantom;
    }
    checks_pending_ = true;  // sent with every new configuration (a snapshot may be dropped)
    const Target* target = phantom.findTarget(target_id);
    if (!target) {
      // No target: show the straight needle at the skin.
      SimSnapshot s;
      s.generation = generation_;
      const SimState st = plant_->initialState(0.0);
      s.needle = plant_->shape(st);
      s.start = plant_->tip(st);
      s.initial_inputs = st.inputs;
      s.has_target_checks = true;
      s.target_checks = target_checks_;
      checks_pending_ = false;
      emit snapshot(s);
      return;
    }
    if (!plan_ || planned_target_ != target_id) {
      plan_ = planTarget(*plant_, *target, 1.0, phantom.planning.entry);
      planned_target_ = target_id;
      ++plans_made_;
    }
    run_ = std::make_unique<ControlRun>(*plant_, *plan_, task, settings);
  } catch (const std::exception& e) {
    // Nothing half-made is kept for the next configuration.
    plant_.reset();
    plan_.reset();
    emit failed(QString::fromStdString(e.what()));
    return;
  }
  publish({});
}

void SimWorker::setOrganMargin(double margin_mm) {
  organ_margin_mm_ = margin_mm;
  if (!plant_) return;
  try {
    target_checks_ = checkTargets(phantom_, *plant_, organ_margin_mm_);
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
    return;
  }
  checks_pending_ = true;
  publish({});
}

void SimWorker::publish(std::vector<StepRecord> new_steps) {
  SimSnapshot s;
  s.generation = generation_;
  s.running = running_;
  if (checks_pending_) {
    s.has_target_checks = true;
    s.target_checks = target_checks_;
    checks_pending_ = false;
  }
  if (run_) {
    s.has_plan = true;
    s.plan = run_->plan();
    s.task = run_->task();
    s.settings = run_->settings();
    s.needle = plant_->shape(run_->plantState());
    s.rest_path = run_->plantState().rest_path.points();
    s.motion = run_->plantState().motion;
    s.initial_inputs = run_->initialInputs();
    s.start = run_->history().empty() ? plant_->tip(run_->plantState()) : run_->history().front().y;
    s.new_steps = std::move(new_steps);
    s.total_steps = static_cast<int>(run_->history().size());
    s.stop = run_->stopReason();
    if (run_->finished()) {
      s.message = tr("run finished after %1 steps: %2")
                      .arg(s.total_steps)
                      .arg(coreWord(stopReasonText(s.stop))) +
                  (run_->message().empty() ? QString() : ": " + QString::fromStdString(run_->message()));
    }
    if (const Eigen::Matrix3d* b = run_->estimatedJacobian()) s.broyden = *b;
    // The nominal model's Jacobian at the plant's state, beside the controller's own.
    Workspace ws = plant_->makeWorkspace();
    SimState st = run_->plantState();
    if (!plant_->tipJacobian(st, ws, s.model_j)) s.model_j.setZero();
  }
  emit snapshot(s);
}

void SimWorker::step() {
  if (!run_ || run_->finished()) return;
  const StepRecord r = run_->step();
  if (run_->finished()) running_ = false;
  publish({r});
}

void SimWorker::run(int interval_ms) {
  if (!run_ || run_->finished()) return;
  running_ = true;
  timer_->setInterval(std::max(0, interval_ms));
  timer_->start();
}

void SimWorker::tick() {
  if (!running_ || !run_) return;
  step();
  if (running_) timer_->start();
}

void SimWorker::pause() {
  running_ = false;
  if (timer_) timer_->stop();
  if (run_) publish({});
}

void SimWorker::reset() {
  running_ = false;
  if (timer_) timer_->stop();
  if (!run_) return;
  ++generation_;
  run_->reset();
  publish({});
}

}  // namespace needlelab::ui
