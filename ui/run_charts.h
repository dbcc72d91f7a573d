#pragma once

#include <QColor>
#include <QPointF>
#include <QVector>
#include <QString>
#include <memory>
#include <vector>

#include "control/step_record.h"
#include "plot/plot.h"

class QWidget;

namespace needlelab {
struct ControllerSettings;
struct Phantom;
struct RunResult;
struct RunTrace;
}  // namespace needlelab

namespace needlelab::ui {

/// One run as the charts draw it.
struct ChartRun {
  QString label;                         ///< For people: "target 9 · point · mechanics −50 %".
  TipState start = TipState::Zero();     ///< Tip before the first step.
  Inputs initial_inputs = Inputs::Zero();
  std::vector<StepRecord> steps;
  std::vector<TipState> desired_path;    ///< The planned path (waypoints and goal).
};

/// A run for the charts: a study's result (with its plan's path when `with_plan`) or a
/// session's kept run (core/study/study.h converts between the two).
[[nodiscard]] ChartRun chartRunOf(const RunResult& run, QString label, bool with_plan);
[[nodiscard]] ChartRun chartRunOf(const RunTrace& run);

/// What the charts would plot for a phantom and controller: their axes' ranges while they
/// have no data (before a run, every series hidden).
struct ChartExtent {
  double depth_mm = 100.0;   ///< Insertion depth 0 … this (the tissue's end).
  double lateral_mm = 10.0;  ///< Lateral positions and the tip within ± this.
  double error_mm = 1.0;     ///< The lateral error within ± this.
  int steps = 100;           ///< Steps 0 … this (a run to the tissue's end).
  double log10_cond = 6.0;   ///< log₁₀ cond(J) 0 … this (the damping bound).
  bool operator==(const ChartExtent&) const = default;
};
/// The extent of `phantom` steered by `settings`: depth to the deepest layer's end (or
/// target), lateral ± 1.25 × the farthest target (at least 2 mm), as many steps as the
/// insertion bound needs to the deepest target, cond to the controller's damping bound.
[[nodiscard]] ChartExtent chartExtentOf(const Phantom& phantom, const ControllerSettings& settings);

/// The live charts of a controlled insertion, shared by the window and headless export:
///   tip:          tip deflection against depth (the true tip; with a sensor that is not
///                 ideal the measurements as dots and the controller's estimate; the plan);
///   inputs:       base (blue, solid) and template (orange, dashed) against step;
///   error:        the lateral error y − y_d against depth (the remaining depth would
///                 dominate ‖(x, y) − goal‖ and make every run the same straight line);
///   conditioning: log₁₀ cond(J) against step;
///   limits:       a strip beneath it, one row per run and limit that acted (regulation,
///                 insertion clip, workspace, damping, budgets, stretch limit) with a mark
///                 at each step in which it did, the row named for its run.
/// Several runs overlay; the legend names them for people.
class RunCharts {
 public:
  explicit RunCharts(QWidget* parent = nullptr);
  ~RunCharts();

  /// Replaces every series (one replace per series: call once per frame at most).
  /// `context` ("target 9 · point stabilisation") goes into the chart titles.
  void show(const std::vector<ChartRun>& runs, const QString& context = {});
  /// The axes' ranges while a chart has nothing to show (a run without steps draws nothing).
  void setExtent(const ChartExtent& extent);

  [[nodiscard]] Plot& tip() { return *tip_; }
  [[nodiscard]] Plot& inputs() { return *inputs_; }
  [[nodiscard]] Plot& error() { return *error_; }
  [[nodiscard]] Plot& conditioning() { return *conditioning_; }
  [[nodiscard]] Plot& limits() { return *limits_; }

  /// Writes <stem>_tip, <stem>_inputs, <stem>_error, <stem>_conditioning, <stem>_limits in each format
  /// ("png", "svg", "pdf") at `size` pixels.
  bool exportAll(const QString& dir, const QString& stem, const QStringList& formats,
                 QString* error, QSize size = kDefaultExportSize);
  /// Writes the same five charts as figures laid out as `options` say (size on paper, DPI,
  /// type size, legend, background).
  bool exportFigures(const QString& dir, const QString& stem, const QStringList& formats,
                     const FigureOptions& options, QString* error);
  /// The charts' names in files and on the command line: tip, inputs, error, conditioning,
  /// limits.
  [[nodiscard]] static QStringList chartNames();
  /// The chart of that name ("cond" is conditioning), or nullptr.
  [[nodiscard]] Plot* chart(const QString& name);
  /// The file names exportAll writes.
  [[nodiscard]] static QStringList exportNames(const QString& stem, const QStringList& formats);
  static constexpr QSize kDefaultExportSize{900, 600};

  /// The planned path's colour, the slice view's (one colour everywhere).
  static inline const QColor kPlannedPathColor{30, 90, 200};
  /// The colour of run i on the tip, error and conditioning charts.
  [[nodiscard]] static QColor color(int i);
  /// The base's and the template's colours for run i on the inputs chart: two families
  /// (blues, oranges), darker for later runs.
  [[nodiscard]] static QColor baseColor(int i);
  [[nodiscard]] static QColor templateColor(int i);

 private:
  std::unique_ptr<Plot> tip_, inputs_, error_, conditioning_, limits_;
};

/// The tip after each step in which the bevel turned (its flip count rose, issue 28), x and y
/// in mm: the slice view's and the tip chart's marks.
[[nodiscard]] QVector<QPointF> bevelFlipMarks(const std::vector<StepRecord>& steps);

/// Renders one study run's charts offscreen to PNG and SVG (needlelab study --plots).
bool renderRunPlots(const ChartRun& run, const QString& dir, const QString& stem,
                    QString* error);

}  // namespace needlelab::ui
