#include "simulation_presenter.h"

#include <QLocale>
#include <QSettings>
#include <QThread>
#include <QTimer>
#include <algorithm>

#include <Eigen/Core>

#include "core_words.h"
#include "control/registry.h"
#include "control/settings.h"
#include "document.h"
#include "phantom/scene_diff.h"
#include "panels/controller_panel.h"
#include "panels/targets_panel.h"
#include "run_charts.h"
#include "slice_view.h"

namespace needlelab::ui {

namespace {

constexpr int kFrameMs = 30;      // chart and view refresh: coalesced, one replace per series
constexpr int kOverlaidRuns = 6;  // kept runs of the target shown beside the live one

/// Matrices one under another (a dock is narrow), four decimals, each under its name.
QString matricesText(const std::vector<std::pair<QString, Eigen::Matrix3d>>& ms) {
  QStringList lines;
  for (const auto& [name, m] : ms) {
    lines << name;
    for (int r = 0; r < 3; ++r) {
      const QLocale shown;  // the window's locale
      lines << QString("[%1 %2 %3]")
                   .arg(shown.toString(m(r, 0), 'f', 4), 7)
                   .arg(shown.toString(m(r, 1), 'f', 4), 7)
                   .arg(shown.toString(m(r, 2), 'f', 4), 7);
    }
  }
  return lines.join("\n");
}

QString vecText(const Eigen::Vector3d& v) {
  const QLocale shown;  // the window's locale
  return QString("[%1 mm, %2 mm, %3 %]")
      .arg(shown.toString(v[0], 'f', 3), shown.toString(v[1], 'f', 3), shown.toString(100.0 * v[2], 'f', 2));
}

}  // namespace

SimulationPresenter::SimulationPresenter(Document& doc, Views views, QObject* parent)
    : QObject(parent), doc_(doc), views_(views) {
  // The simulation thread.
  thread_ = new QThread(this);
  worker_ = new SimWorker;
  organ_margin_mm_ = QSettings().value("plan/organ_margin_mm", kDefaultOrganMarginMm).toDouble();
  worker_->setOrganMargin(organ_margin_mm_);  // before it runs on its thread (no plant yet)
  views_.targets->setOrganMargin(organ_margin_mm_);
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(this, &SimulationPresenter::configureRequested, worker_, &SimWorker::configure);
  connect(this, &SimulationPresenter::stepRequested, worker_, &SimWorker::step);
  connect(this, &SimulationPresenter::runRequested, worker_, &SimWorker::run);
  connect(this, &SimulationPresenter::pauseRequested, worker_, &SimWorker::pause);
  connect(this, &SimulationPresenter::resetRequested, worker_, &SimWorker::reset);
  connect(worker_, &SimWorker::snapshot, this, &SimulationPresenter::onSnapshot);
  connect(worker_, &SimWorker::failed, this, [this](const QString& m) {
    failure_ = m;
    emit message(m);
  });
  thread_->start();

  // Frame timer: render what arrived since the last frame.
  frame_timer_ = new QTimer(this);
  frame_timer_->setInterval(kFrameMs);
  connect(frame_timer_, &QTimer::timeout, this, &SimulationPresenter::renderFrame);
  frame_timer_->start();

  // The document drives the view and the simulation.
  connect(&doc_, &Document::phantomChanged, this, [this] {
    views_.slice->setPhantom(doc_.phantom());
    views_.slice->setSelectedTarget(doc_.selectedTarget());
    reconfigure();
  });
  connect(&doc_, &Document::selectionChanged, this, [this](int id) {
    views_.slice->setSelectedTarget(id);
    reconfigure();
  });
  connect(&doc_, &Document::controllerChanged, this, &SimulationPresenter::reconfigure);
  connect(&doc_, &Document::runsChanged, this, [this] { frame_dirty_ = true; });
}

SimulationPresenter::~SimulationPresenter() {
  thread_->quit();
  thread_->wait();
}

void SimulationPresenter::step() { emit stepRequested(); }
void SimulationPresenter::run(int interval_ms) { emit runRequested(interval_ms); }
void SimulationPresenter::pause() { emit pauseRequested(); }
void SimulationPresenter::reset() { emit resetRequested(); }

void SimulationPresenter::discardLiveRun() {
  live_ = ChartRun{};
  live_saved_steps_ = 0;
}

void SimulationPresenter::reconfigure() {
  failure_.clear();
  keepLiveRun();
  discardLiveRun();
  accepted_generation_ = snapshot_.generation + 1;
  // Empty charts show what this phantom and controller would plot.
  views_.charts->setExtent(chartExtentOf(doc_.phantom(), doc_.controller()));
  emit configureRequested(doc_.phantom(), doc_.selectedTarget(), doc_.task(), doc_.controller());
  emit liveRunChanged();
}

std::optional<RunTrace> SimulationPresenter::liveTrace() const {
  if (live_.steps.empty() || !snapshot_.has_plan) return std::nullopt;
  RunTrace t;
  t.label = live_.label.toStdString();
  t.target_id = snapshot_.plan.target.id;
  // The run's own task and controller, not what the panel shows now.
  t.task = snapshot_.task;
  t.controller = snapshot_.settings;
  t.stop = snapshot_.stop;
  if (!live_.steps.empty()) t.message = live_.steps.back().message;
  t.initial_inputs = live_.initial_inputs;
  t.steps = live_.steps;
  return t;
}

RunResult SimulationPresenter::liveResult() const {
  if (std::optional<RunTrace> t = liveTrace()) {
    // With the plant's model, as a study's: the template's effort where it held the needle,
    // the bevel's flips at the phantom's cost.
    const NeedleModel model(doc_.phantom().scene);
    return resultOf(*t, snapshot_.plan, snapshot_.settings.name, &model);
  }
  RunResult r;  // no steps yet
  r.plan = snapshot_.plan;
  r.task = snapshot_.task;
  r.settings = snapshot_.settings;
  r.controller = snapshot_.settings.name;
  r.initial_inputs = live_.initial_inputs;
  return r;
}

void SimulationPresenter::keepLiveRun() {
  // A run with steps is kept, for overlaying and in the session.
  if (std::optional<RunTrace> t = liveTrace()) {
    live_saved_steps_ = 0;
    doc_.keepRun(std::move(*t));
  }
}

void SimulationPresenter::showStudyRuns(const std::vector<RunResult>& runs) {
  std::vector<ChartRun> charts;
  for (const RunResult& r : runs) {
    // The plan once: the study's runs share their target's.
    charts.push_back(chartRunOf(r, runLabel(r.plan.target.id, r.task, r.settings), charts.empty()));
  }
  views_.charts->show(charts, runs.empty() ? QString()
                                           : tr("study, target %1 · %2")
                                                 .arg(runs.front().plan.target.id)
                                                 .arg(taskName(runs.front().task) == std::string("path")
                                                          ? tr("path following")
                                                          : tr("point stabilisation")));
  charts_frozen_ = true;  // until the next live step
}

void SimulationPresenter::onSnapshot(const SimSnapshot& s) {
  if (s.generation < accepted_generation_) return;  // from a scene already replaced
  if (s.generation != snapshot_.generation) {
    // A reset or a new scene: a run that moved is kept.
    keepLiveRun();
    discardLiveRun();
  }
  snapshot_ = s;
  live_.steps.insert(live_.steps.end(), s.new_steps.begin(), s.new_steps.end());
  live_.start = s.start;
  live_.initial_inputs = s.initial_inputs;
  live_.label = runLabel(s.plan.target.id, s.task, s.settings);
  live_.desired_path.clear();
  if (s.has_plan) {
    live_.desired_path = s.plan.waypoints;
    live_.desired_path.push_back(s.plan.goal);
  }
  if (s.has_target_checks) {
    // A new phantom or margin: entries, holes and warnings changed.
    target_checks_ = s.target_checks;
    views_.targets->setTargetChecks(s.target_checks);
    QMap<int, TargetInfo> info;
    for (const auto& [id, c] : s.target_checks) {
      QStringList warnings;
      for (const TargetWarning& w : c.warnings) warnings << QString::fromStdString(warningText(w, windowWords()));
      info[id] = {c.y_entry_mm, QString::fromStdString(templateHoleName(c.hole)), warnings};
    }
    views_.slice->setTargetInfo(info);
  }
  if (!s.message.isEmpty()) emit message(s.message);
  frame_dirty_ = true;
  emit liveRunChanged();
}

void SimulationPresenter::renderFrame() {
  if (!frame_dirty_) return;
  frame_dirty_ = false;

  // Slice overlay.
  SliceOverlay o;
  o.needle = snapshot_.needle;
  o.rest_path = snapshot_.rest_path;
  o.motion = snapshot_.motion;
  o.lambda_warn = doc_.phantom().scene.tissue.lambda_warn;
  if (!live_.steps.empty()) o.template_shift_mm = live_.steps.back().inputs[2] - live_.initial_inputs[2];
  for (const TipState& d : live_.desired_path) o.desired_path.append({d[0], d[1]});
  o.tip_trace.append({live_.start[0], live_.start[1]});
  for (const StepRecord& r : live_.steps) o.tip_trace.append({r.y_after[0], r.y_after[1]});
  o.bevel_flips = bevelFlipMarks(live_.steps);
  if (!live_.steps.empty() && live_.steps.back().predicted.count > 0) {  // predictive controllers
    const StepRecord& r = live_.steps.back();
    o.predicted_tips.append({r.y[0], r.y[1]});
    for (int k = 0; k < r.predicted.count; ++k) o.predicted_tips.append({r.predicted.tips[k][0], r.predicted.tips[k][1]});
  }
  // Stretches of the planned path and of the needle near an organ at risk (once a frame;
  // the live values read them too).
  near_ = nearOrgans();
  for (const auto* stretches : {&near_.planned, &near_.needle}) {
    for (const auto& [segment, line] : *stretches) o.warning_segments.append(line);
  }
  views_.slice->setOverlay(o);
  // Charts: the newest kept runs of the same target, then the live one.
  std::vector<ChartRun> runs;
  const std::vector<RunTrace>& kept = doc_.keptRuns();
  QStringList other_phantom;  // a kept run made with another scene: its label and how
  for (auto it = kept.rbegin(); it != kept.rend() && static_cast<int>(runs.size()) < kOverlaidRuns; ++it) {
    if (!snapshot_.has_plan || it->target_id != snapshot_.plan.target.id) continue;
    ChartRun c = chartRunOf(*it);
    if (it->scene) {
      c.label += tr(" · other phantom");
      QStringList how;
      for (const std::string& d : sceneDifferences(*it->scene, doc_.phantom().scene)) how << QString::fromStdString(d);
      other_phantom.prepend(QString::fromStdString(it->label) + ": " + how.join("; "));
    }
    runs.insert(runs.begin(), std::move(c));
  }
  const QString note = other_phantom.isEmpty() ? QString()
                       : other_phantom.size() == 1
                           ? tr("⚠ 1 kept run: other phantom")
                           : tr("⚠ %1 kept runs: other phantom").arg(other_phantom.size());
  const QString details = other_phantom.isEmpty() ? QString()
                          : tr("Made with another phantom than the one shown:") + "\n" + other_phantom.join("\n");
  if (note != kept_note_ || details != kept_details_) {
    kept_note_ = note;
    kept_details_ = details;
    emit keptRunsNote(note, details);
  }
  runs.push_back(live_);
  if (runs.size() > 1) runs.back().label += " (live)";  // beside kept runs of the same name
  QString context;
  if (snapshot_.has_plan) {
    // The task in the title only when every overlaid run has it (else the legend says).
    const QString task = snapshot_.task == Task::kPathFollowing ? "path" : "point";
    bool one_task = true;
    for (const ChartRun& r : runs) one_task = one_task && r.label.section(" · ", 1, 1) == task;
    context = tr("target %1").arg(snapshot_.plan.target.id);
    if (one_task) context += " · " + (task == "path" ? tr("path following") : tr("point stabilisation"));
  }
  if (!charts_frozen_ || !live_.steps.empty()) {
    charts_frozen_ = false;
    views_.charts->show(runs, context);
  }
  views_.controller->setLiveText(liveValuesText());
  views_.controller->setJacobiansText(jacobiansText());
  const bool finished = snapshot_.stop != StopReason::kRunning;
  QString reason = coreWord(stopReasonText(snapshot_.stop));
  if (finished && !live_.steps.empty() && !live_.steps.back().message.empty()) {
    reason += " (" + QString::fromStdString(live_.steps.back().message) + ")";
  }
  views_.controller->setRunState(snapshot_.running, finished && snapshot_.has_plan,
                                 static_cast<int>(live_.steps.size()), reason);
}

QString SimulationPresenter::runLabel(int target_id, Task task, const ControllerSettings& settings) {
  return QString::fromStdString(runDisplayName(target_id, task, settings, windowWords()));
}

QString SimulationPresenter::jacobiansText() const {
  if (!snapshot_.has_plan) return {};
  std::vector<std::pair<QString, Eigen::Matrix3d>> ms;
  if (!live_.steps.empty()) ms.push_back({tr("J used (this step)"), live_.steps.back().jacobian});
  if (snapshot_.broyden.cwiseAbs().maxCoeff() > 0.0) ms.push_back({tr("data-driven J (Broyden)"), snapshot_.broyden});
  ms.push_back({tr("mechanics J (nominal model)"), snapshot_.model_j});
  return tr("rows x, y, slope;\ncolumns x_base, y_base, y_template") + "\n" + matricesText(ms);
}

SimulationPresenter::NearOrgans SimulationPresenter::nearOrgans() const {
  NearOrgans out;
  if (!snapshot_.has_plan) return out;
  const Phantom& phantom = doc_.phantom();
  auto collect = [&](const Polyline& path, std::vector<std::pair<OrganProximity, QLineF>>& into) {
    for (const OrganProximity& p : organsNear(phantom, path, organMarginMm())) {
      for (std::size_t s = p.first_segment; s <= p.last_segment; ++s) {
        into.push_back({p, QLineF(path[s][0], path[s][1], path[s + 1][0], path[s + 1][1])});
      }
    }
  };
  collect(plannedTipPath(snapshot_.plan), out.planned);
  // The needle inside the tissue (x ≥ 0): the part before the skin is in the template's air.
  Polyline needle;
  const NeedleShape& n = snapshot_.needle;
  for (std::size_t i = 0; i < n.x_mm.size(); ++i) {
    if (n.x_mm[i] >= 0.0) needle.push_back({n.x_mm[i], n.y_mm[i]});
  }
  collect(needle, out.needle);
  return out;
}

void SimulationPresenter::setOrganMarginMm(double margin_mm) {
  if (margin_mm == organ_margin_mm_) return;
  organ_margin_mm_ = margin_mm;
  QSettings().setValue("plan/organ_margin_mm", margin_mm);
  views_.targets->setOrganMargin(margin_mm);
  // The worker checks the targets again and sends them; the live run goes on.
  QMetaObject::invokeMethod(worker_, [w = worker_, margin_mm] { w->setOrganMargin(margin_mm); });
  frame_dirty_ = true;
}

QString SimulationPresenter::liveValuesText() const {
  if (!snapshot_.has_plan) return tr("Select or add a target to plan and steer.");
  const QLocale shown;  // numbers as the window's locale writes them
  QString t;
  t += tr("target %1: goal %2").arg(snapshot_.plan.target.id).arg(vecText(snapshot_.plan.goal)) + "\n";
  t += tr("entry offset %1 mm · step %2").arg(shown.toString(snapshot_.plan.y_entry_mm, 'f', 3)).arg(live_.steps.size()) + "\n";
  if (!live_.steps.empty()) {
    const StepRecord& r = live_.steps.back();
    t += "y    " + vecText(r.y_after) + "\n";
    t += "y_d  " + vecText(r.y_desired) + "\n";
    t += tr("error %1 mm · lateral %2 mm\ncond(J) %3%4")
             .arg(shown.toString(r.err_mm, 'f', 3), shown.toString(r.y_after[1] - r.y_desired[1], 'f', 3),
                  shown.toString(r.condition, 'g', 4), r.damped ? tr(" (damped)") : QString()) +
         "\n";
    QStringList sat;
    if (r.regulated) sat << tr("regulated");
    if (r.insertion_clipped) sat << tr("insertion clipped");
    if (r.lateral_limited) sat << tr("workspace limit");
    if (r.base_budget_active) sat << tr("base budget");
    if (r.template_budget_active) sat << tr("template budget");
    if (r.stretch_active) sat << tr("stretch limit");
    if (!sat.isEmpty()) t += tr("active: %1").arg(sat.join(", ")) + "\n";
    t += tr("stretch λ %1").arg(shown.toString(r.min_stretch, 'f', 3));
    if (r.predicted_stretch > 0.0) t += tr(" (model predicted %1)").arg(shown.toString(r.predicted_stretch, 'f', 3));
    t += "\n";
    // The run's most compressed moment: over-compression mid-run is gone by the end.
    const auto worst = std::min_element(live_.steps.begin(), live_.steps.end(),
                                        [](const StepRecord& a, const StepRecord& b) { return a.min_stretch < b.min_stretch; });
    const double warn = doc_.phantom().scene.tissue.lambda_warn;
    t += tr("run's min λ %1 at step %2")
             .arg(shown.toString(worst->min_stretch, 'f', 3))
             .arg(worst - live_.steps.begin() + 1) + "\n";
    if (worst->min_stretch < warn) t += "  " + tr("below the warning level %1").arg(shown.toString(warn, 'g', QLocale::FloatingPointShortest)) + "\n";
    if (r.ls_residual > 0.0) t += tr("least-squares residual %1").arg(shown.toString(r.ls_residual, 'g', 3)) + "\n";
    if (selectsBevel(snapshot_.settings.inputs)) {  // bevel steering: its side, fraction, turns
      t += tr("bevel %1 · F %2 · %3 flips")
               .arg(r.bevel_orientation > 0 ? tr("as the phantom") : tr("turned 180°"),
                    shown.toString(r.bevel_fraction, 'f', 2), QString::number(r.bevel_flips)) + "\n";
    }
    // The needle near an organ at risk (one line per organ and stretch).
    std::vector<OrganProximity> seen;
    for (const auto& [p, line] : near_.needle) {
      if (seen.empty() || seen.back().first_segment != p.first_segment || seen.back().organ != p.organ) {
        seen.push_back(p);
        t += tr("needle %1").arg(QString::fromStdString(proximityText(p, windowWords()))) + "\n";
      }
    }
    if (r.stop != StopReason::kRunning && !r.message.empty()) t += QString::fromStdString(r.message) + "\n";
  }
  return t.trimmed();
}

}  // namespace needlelab::ui
