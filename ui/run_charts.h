#pragma once

#include <QColor>
#include <QString>
#include <memory>
#include <vector>

#include "control/step_record.h"
#include "plot/plot.h"

class QWidget;

namespace needlelab::ui {

/// One run as the charts draw it.
struct ChartRun {
  QString label;
  TipState start = TipState::Zero();     ///< Tip before the first step.
  Inputs initial_inputs = Inputs::Zero();
  std::vector<StepRecord> steps;
  std::vector<TipState> desired_path;    ///< The planned path (waypoints and goal).
};

/// The live charts of a controlled insertion, shared by the window and headless export:
/// tip deflection against depth (the true tip, and with a sensor that is not ideal the
/// measurements as dots and the controller's estimate; the planned path), base and
/// template against step, tip error against step. Several runs overlay in distinct colours.
class RunCharts {
 public:
  explicit RunCharts(QWidget* parent = nullptr);
  ~RunCharts();

  /// Replaces every series (one replace per series: call once per frame at most).
  void show(const std::vector<ChartRun>& runs);

  [[nodiscard]] Plot& tip() { return *tip_; }
  [[nodiscard]] Plot& inputs() { return *inputs_; }
  [[nodiscard]] Plot& error() { return *error_; }

  /// Writes <stem>_tip, <stem>_inputs, <stem>_error in each format ("png", "svg", "pdf").
  bool exportAll(const QString& dir, const QString& stem, const QStringList& formats,
                 QString* error);
  /// The file names exportAll writes.
  [[nodiscard]] static QStringList exportNames(const QString& stem, const QStringList& formats);

  /// The colour of run i.
  [[nodiscard]] static QColor color(int i);

 private:
  std::unique_ptr<Plot> tip_, inputs_, error_;
};

/// Renders one study run's charts offscreen to PNG and SVG (needlelab study --plots).
bool renderRunPlots(const ChartRun& run, const QString& dir, const QString& stem,
                    QString* error);

}  // namespace needlelab::ui
