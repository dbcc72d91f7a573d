#include "run_charts.h"

#include "control/settings.h"
#include "phantom/phantom.h"
#include "study/study.h"

#include <QCoreApplication>
#include <QDir>
#include <QStringList>
#include <QWidget>
#include <algorithm>
#include <cmath>

namespace needlelab::ui {

namespace {

/// The charts' words (titles, axes, legend names), translated as the window speaks.
struct RunChartsText {
  Q_DECLARE_TR_FUNCTIONS(RunCharts)
};

/// The limits reported per step, in the limits strip's rows (top to bottom within a run).
struct Flag {
  const char* id;
  const char* label;
  bool StepRecord::*member;
  QColor color;
};
const Flag kFlags[] = {
    // Colours apart from the runs' (RunCharts::color): greys, black, pinks, gold.
    {"regulated", QT_TRANSLATE_NOOP("RunCharts", "lateral step regulated"), &StepRecord::regulated, QColor(127, 127, 127)},
    {"clipped", QT_TRANSLATE_NOOP("RunCharts", "insertion clipped"), &StepRecord::insertion_clipped, QColor(0, 0, 0)},
    {"workspace", QT_TRANSLATE_NOOP("RunCharts", "workspace limit"), &StepRecord::lateral_limited, QColor(227, 119, 194)},
    {"damped", QT_TRANSLATE_NOOP("RunCharts", "damped (cond bound)"), &StepRecord::damped, QColor(120, 60, 120)},
    {"base_budget", QT_TRANSLATE_NOOP("RunCharts", "base budget"), &StepRecord::base_budget_active, QColor(200, 160, 0)},
    {"template_budget", QT_TRANSLATE_NOOP("RunCharts", "template budget"), &StepRecord::template_budget_active, QColor(160, 100, 40)},
    {"stretch", QT_TRANSLATE_NOOP("RunCharts", "stretch limit"), &StepRecord::stretch_active, QColor(255, 80, 80)},
};

QString titled(const QString& what, const QString& context) {
  return context.isEmpty() ? what : what + " — " + context;
}

/// Legend names: the parts of "target 9 · point · mechanics −50 %" that differ between the
/// runs (what they share is in the title), "(live)" kept, repeated names numbered.
QStringList legendLabels(const std::vector<ChartRun>& runs, const QString& context) {
  const QString kLive = " (live)";
  std::vector<QStringList> parts;
  for (const ChartRun& r : runs) {
    QString l = r.label;
    if (l.endsWith(kLive)) l.chop(kLive.size());
    parts.push_back(l.split(" · "));
  }
  QStringList out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    QStringList kept;
    for (int k = 0; k < parts[i].size(); ++k) {
      bool common = !context.isEmpty() && runs.size() > 0;
      for (const QStringList& p : parts) common = common && p.size() == parts[i].size() && p[k] == parts[i][k];
      // A part shared by every run is dropped, except the controller when all are shared.
      if (!common || (k == parts[i].size() - 1 && kept.isEmpty())) kept << parts[i][k];
    }
    QString label = kept.join(" · ");
    if (runs[i].label.endsWith(kLive)) label += kLive;
    out << label;
  }
  // The same run kept twice (a reset replays it): "… (2)".
  for (int i = 0; i < out.size(); ++i) {
    int n = 1;
    for (int j = 0; j < i; ++j) n += out[j] == out[i] || out[j].startsWith(out[i] + " (");
    if (n > 1) out[i] += QString(" (%1)").arg(n);
  }
  return out;
}

}  // namespace

RunCharts::RunCharts(QWidget* parent)
    : tip_(makePlot(parent)),
      inputs_(makePlot(parent)),
      error_(makePlot(parent)),
      conditioning_(makePlot(parent)),
      limits_(makePlot(parent)) {
  tip_->setAxisTitles(RunChartsText::tr("depth x [mm]"), RunChartsText::tr("tip y [mm]"));
  inputs_->setAxisTitles(RunChartsText::tr("step"), RunChartsText::tr("lateral y [mm]"));
  error_->setAxisTitles(RunChartsText::tr("depth x [mm]"), RunChartsText::tr("y − y_d [mm]"));
  conditioning_->setAxisTitles(RunChartsText::tr("step"), RunChartsText::tr("log₁₀ cond(J)"));
  limits_->setAxisTitles(RunChartsText::tr("step"), RunChartsText::tr("row: run · limit"));
  setExtent(ChartExtent{});
  show({});
}

ChartExtent chartExtentOf(const Phantom& phantom, const ControllerSettings& settings) {
  ChartExtent e;
  double depth = 0.0, lateral = 0.0, deepest_target = 0.0;
  for (const Layer& l : phantom.scene.tissue.layers) depth = std::max(depth, l.x_end_mm);
  for (const Target& t : phantom.targets) {
    deepest_target = std::max(deepest_target, t.depth_mm);
    lateral = std::max(lateral, std::abs(t.y_mm));
  }
  depth = std::max(depth, deepest_target);
  if (depth > 0.0) e.depth_mm = depth;
  e.lateral_mm = std::max(2.0, 1.25 * lateral);
  const double to_reach = deepest_target > 0.0 ? deepest_target : e.depth_mm;
  if (settings.max_insertion_step_mm > 0.0) {
    e.steps = std::clamp(static_cast<int>(std::ceil(to_reach / settings.max_insertion_step_mm)), 5,
                         std::max(5, settings.max_steps));
  }
  if (settings.condition_bound > 1.0) e.log10_cond = std::log10(settings.condition_bound);
  return e;
}

void RunCharts::setExtent(const ChartExtent& e) {
  const double steps = e.steps;
  tip_->setEmptyRanges({0.0, e.depth_mm}, {-e.lateral_mm, e.lateral_mm});
  inputs_->setEmptyRanges({0.0, steps}, {-e.lateral_mm, e.lateral_mm});
  error_->setEmptyRanges({0.0, e.depth_mm}, {-e.error_mm, e.error_mm});
  conditioning_->setEmptyRanges({0.0, steps}, {0.0, e.log10_cond});
  limits_->setEmptyRanges({0.0, steps}, {0.0, 2.0});  // rows from 1 up
}

RunCharts::~RunCharts() = default;

QColor RunCharts::color(int i) {
  static const QColor kPalette[] = {QColor(31, 119, 180), QColor(214, 39, 40),
                                    QColor(44, 160, 44),  QColor(148, 103, 189),
                                    QColor(140, 86, 75),  QColor(23, 190, 207),
                                    QColor(188, 189, 34)};
  return kPalette[i % 7];
}

QColor RunCharts::baseColor(int i) {
  static const QColor kBlues[] = {QColor(31, 119, 180), QColor(23, 190, 207), QColor(57, 59, 121),
                                  QColor(107, 174, 214), QColor(49, 130, 189), QColor(8, 69, 148),
                                  QColor(0, 128, 128)};
  return kBlues[i % 7];
}

QColor RunCharts::templateColor(int i) {
  static const QColor kOranges[] = {QColor(255, 127, 14), QColor(214, 39, 40), QColor(140, 45, 4),
                                    QColor(253, 174, 107), QColor(230, 85, 13), QColor(166, 54, 3),
                                    QColor(200, 120, 0)};
  return kOranges[i % 7];
}

void RunCharts::show(const std::vector<ChartRun>& runs, const QString& context) {
  tip_->setTitle(titled(RunChartsText::tr("Tip deflection against depth"), context));
  inputs_->setTitle(titled(RunChartsText::tr("Base and template lateral position"), context));
  error_->setTitle(titled(RunChartsText::tr("Lateral error against depth"), context));
  conditioning_->setTitle(titled(RunChartsText::tr("Conditioning of J"), context));
  limits_->setTitle(titled(RunChartsText::tr("Limits that acted (a mark per step)"), context));
  QStringList tip_ids, input_ids, error_ids, cond_ids, limit_ids;
  // The limits strip: one row per run and limit that acted, the first run's rows on top.
  struct LimitRow {
    QString id, label;
    QColor color;
    QVector<QPointF> marks;
  };
  std::vector<LimitRow> limit_rows;
  const QStringList labels = legendLabels(runs, context);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ChartRun& r = runs[i];
    const QString& label = labels[static_cast<int>(i)];
    const QColor c = color(static_cast<int>(i));
    const QString id = QString::number(i);
    // A run without steps draws nothing (its start alone would be a lone point, at the
    // origin for a run not yet configured).
    QVector<QPointF> tip, base, templ, err, cond, desired, measured, predicted, aim, estimate;
    if (!r.steps.empty()) {
      tip = estimate = {{r.start[0], r.start[1]}};
      base = {{0, r.initial_inputs[1]}};
      templ = {{0, r.initial_inputs[2]}};
    }
    bool sensed = false;  // a sensor that is not the truth: measurements and estimate shown
    QVector<QPointF> flags[std::size(kFlags)];
    for (const StepRecord& s : r.steps) {
      const double n = s.step + 1.0;
      tip.append({s.y_after[0], s.y_after[1]});
      base.append({n, s.inputs[1]});
      templ.append({n, s.inputs[2]});
      err.append({s.y_after[0], s.y_after[1] - s.y_desired[1]});
      if (s.condition > 0.0 && std::isfinite(s.condition)) cond.append({n, std::log10(s.condition)});
      for (std::size_t f = 0; f < std::size(kFlags); ++f) {
        if (s.*kFlags[f].member) flags[f].append({n, 0.0});
      }
      if (s.measured) measured.append({s.y_meas[0], s.y_meas[1]});
      estimate.append({s.y_est[0], s.y_est[1]});
      // Predictive controllers: the tip their plan foresaw after this step's move.
      if (s.predicted.count > 0) predicted.append({s.predicted.tips[0][0], s.predicted.tips[0][1]});
      // A moving tissue carries the path and the target: what the controller aimed at.
      if (!s.motion.empty()) aim.append({s.y_desired[0], s.y_desired[1]});
      sensed = sensed || !s.measured || s.y_meas != s.y_after || s.y_est != s.y_after;
    }
    for (const TipState& d : r.desired_path) desired.append({d[0], d[1]});
    tip_->setSeries("tip" + id, label, tip, c);
    tip_ids << "tip" + id;
    if (sensed) {
      tip_->setSeries("measured" + id, label + ": " + RunChartsText::tr("measured"), measured, c.darker(130), SeriesStyle::kMarkers);
      tip_->setSeries("estimate" + id, label + ": " + RunChartsText::tr("estimate"), estimate, c.lighter(130), SeriesStyle::kDashed);
      tip_ids << "measured" + id << "estimate" + id;
    }
    // Where the bevel turned (issue 28), on the tip's path.
    if (const QVector<QPointF> flips = bevelFlipMarks(r.steps); !flips.isEmpty()) {
      tip_->setSeries("flips" + id, label + ": " + RunChartsText::tr("bevel turned"), flips, QColor(148, 52, 200),
                      SeriesStyle::kMarkers);
      tip_ids << "flips" + id;
    }
    if (!predicted.isEmpty()) {
      tip_->setSeries("predicted" + id, label + ": " + RunChartsText::tr("predicted"), predicted, c.darker(150), SeriesStyle::kMarkers);
      tip_ids << "predicted" + id;
    }
    // The planned path in the slice view's colour, once for the runs that share it.
    bool drawn_before = false;
    for (std::size_t j = 0; j < i && !drawn_before; ++j) drawn_before = runs[j].desired_path == r.desired_path;
    if (!desired.isEmpty() && !drawn_before) {
      bool shared = true;
      for (const ChartRun& other : runs) {
        shared = shared && (other.desired_path.empty() || other.desired_path == r.desired_path);
      }
      const QString name = desired.size() == 1 ? RunChartsText::tr("goal") : RunChartsText::tr("planned path");
      tip_->setSeries("desired" + id, shared ? name : label + ": " + name, desired, kPlannedPathColor,
                      desired.size() == 1 ? SeriesStyle::kMarkers : SeriesStyle::kDotted);
      tip_ids << "desired" + id;
    }
    if (!aim.isEmpty()) {
      tip_->setSeries("aim" + id, label + ": " + RunChartsText::tr("aim, moved with the tissue"), aim, c.darker(120),
                      SeriesStyle::kDashed);
      tip_ids << "aim" + id;
    }
    inputs_->setSeries("base" + id, label + ": " + RunChartsText::tr("base"), base, baseColor(static_cast<int>(i)));
    inputs_->setSeries("template" + id, label + ": " + RunChartsText::tr("template"), templ, templateColor(static_cast<int>(i)),
                       SeriesStyle::kDashed);
    input_ids << "base" + id << "template" + id;
    error_->setSeries("error" + id, label, err, c);
    error_ids << "error" + id;
    conditioning_->setSeries("cond" + id, label + ": " + RunChartsText::tr("cond(J)"), cond, c);
    cond_ids << "cond" + id;
    for (std::size_t f = 0; f < std::size(kFlags); ++f) {
      if (flags[f].isEmpty()) continue;
      limit_rows.push_back({QString(kFlags[f].id) + id, label + ": " + RunChartsText::tr(kFlags[f].label), kFlags[f].color, flags[f]});
    }
  }
  // Rows from the top: the first run's first limit at the largest y.
  const double rows = static_cast<double>(limit_rows.size());
  for (std::size_t k = 0; k < limit_rows.size(); ++k) {
    LimitRow& row = limit_rows[k];
    for (QPointF& p : row.marks) p.setY(rows - static_cast<double>(k));
    limits_->setSeries(row.id, row.label, row.marks, row.color, SeriesStyle::kMarkers);
    limit_ids << row.id;
  }
  tip_->finishFrame(tip_ids);
  inputs_->finishFrame(input_ids);
  error_->finishFrame(error_ids);
  conditioning_->finishFrame(cond_ids);
  limits_->finishFrame(limit_ids);
}

QStringList RunCharts::chartNames() { return {"tip", "inputs", "error", "conditioning", "limits"}; }

Plot* RunCharts::chart(const QString& name) {
  if (name == "tip") return tip_.get();
  if (name == "inputs") return inputs_.get();
  if (name == "error") return error_.get();
  if (name == "conditioning" || name == "cond") return conditioning_.get();
  if (name == "limits") return limits_.get();
  return nullptr;
}

QStringList RunCharts::exportNames(const QString& stem, const QStringList& formats) {
  QStringList names;
  for (const QString& chart : chartNames()) {
    for (const QString& f : formats) names << stem + "_" + chart + "." + f;
  }
  return names;
}

bool RunCharts::exportAll(const QString& dir, const QString& stem, const QStringList& formats,
                          QString* error, QSize size) {
  for (const QString& name : chartNames()) {
    for (const QString& f : formats) {
      const QString file = QDir(dir).filePath(stem + "_" + name + "." + f);
      if (!chart(name)->exportTo(file, size, error)) return false;
    }
  }
  return true;
}

bool RunCharts::exportFigures(const QString& dir, const QString& stem, const QStringList& formats,
                              const FigureOptions& options, QString* error) {
  for (const QString& name : chartNames()) {
    for (const QString& f : formats) {
      const QString file = QDir(dir).filePath(stem + "_" + name + "." + f);
      if (!chart(name)->exportFigure(file, options, error)) return false;
    }
  }
  return true;
}

ChartRun chartRunOf(const RunResult& run, QString label, bool with_plan) {
  ChartRun c;
  c.label = std::move(label);
  c.initial_inputs = run.initial_inputs;
  c.steps = run.history;
  c.start = run.history.empty() ? TipState::Zero() : run.history.front().y;
  if (with_plan) {
    c.desired_path = run.plan.waypoints;
    c.desired_path.push_back(run.plan.goal);
  }
  return c;
}

ChartRun chartRunOf(const RunTrace& run) {
  ChartRun c;
  c.label = QString::fromStdString(run.label);
  c.initial_inputs = run.initial_inputs;
  c.steps = run.steps;
  c.start = run.steps.empty() ? TipState::Zero() : run.steps.front().y;
  return c;
}

QVector<QPointF> bevelFlipMarks(const std::vector<StepRecord>& steps) {
  QVector<QPointF> out;
  int flips = 0;
  for (const StepRecord& s : steps) {
    if (s.bevel_flips > flips) out.append({s.y_after[0], s.y_after[1]});
    flips = s.bevel_flips;
  }
  return out;
}

bool renderRunPlots(const ChartRun& run, const QString& dir, const QString& stem,
                    QString* error) {
  RunCharts charts;
  charts.show({run}, run.label);
  return charts.exportAll(dir, stem, {"png", "svg"}, error);
}

}  // namespace needlelab::ui
