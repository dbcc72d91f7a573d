#include "run_charts.h"

#include <QDir>
#include <QStringList>
#include <QWidget>

namespace needlelab::ui {

RunCharts::RunCharts(QWidget* parent)
    : tip_(makePlot(parent)), inputs_(makePlot(parent)), error_(makePlot(parent)) {
  tip_->setTitle("Needle tip");
  tip_->setAxisTitles("tip depth x [mm]", "tip deflection y [mm]");
  inputs_->setTitle("Base and template inputs");
  inputs_->setAxisTitles("control step n", "lateral position y [mm]");
  error_->setTitle("Tip error to the goal");
  error_->setAxisTitles("control step n", "error ‖(x, y) − goal‖ [mm]");
}

RunCharts::~RunCharts() = default;

QColor RunCharts::color(int i) {
  static const QColor kPalette[] = {QColor(31, 119, 180), QColor(214, 39, 40),
                                    QColor(44, 160, 44),  QColor(255, 127, 14),
                                    QColor(148, 103, 189), QColor(140, 86, 75)};
  return kPalette[i % 6];
}

void RunCharts::show(const std::vector<ChartRun>& runs) {
  QStringList tip_ids, input_ids, error_ids;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ChartRun& r = runs[i];
    const QColor c = color(static_cast<int>(i));
    const QString id = QString::number(i);
    QVector<QPointF> tip{{r.start[0], r.start[1]}}, base{{0, r.initial_inputs[1]}},
        templ{{0, r.initial_inputs[2]}}, err, desired, measured, estimate{{r.start[0], r.start[1]}};
    bool sensed = false;  // a sensor that is not the truth: measurements and estimate shown
    for (const StepRecord& s : r.steps) {
      tip.append({s.y_after[0], s.y_after[1]});
      base.append({s.step + 1.0, s.inputs[1]});
      templ.append({s.step + 1.0, s.inputs[2]});
      err.append({s.step + 1.0, s.err_mm});
      if (s.measured) measured.append({s.y_meas[0], s.y_meas[1]});
      estimate.append({s.y_est[0], s.y_est[1]});
      sensed = sensed || !s.measured || s.y_meas != s.y_after || s.y_est != s.y_after;
    }
    for (const TipState& d : r.desired_path) desired.append({d[0], d[1]});
    tip_->setSeries("tip" + id, r.label + ": tip", tip, c);
    tip_ids << "tip" + id;
    if (sensed) {
      tip_->setSeries("measured" + id, r.label + ": measured", measured, c.darker(130), SeriesStyle::kMarkers);
      tip_->setSeries("estimate" + id, r.label + ": estimate", estimate, c.lighter(130), SeriesStyle::kDashed);
      tip_ids << "measured" + id << "estimate" + id;
    }
    if (!desired.isEmpty()) {
      tip_->setSeries("desired" + id, r.label + ": planned path", desired, c.lighter(150), SeriesStyle::kDashed);
      tip_ids << "desired" + id;
    }
    inputs_->setSeries("base" + id, r.label + ": base", base, c);
    inputs_->setSeries("template" + id, r.label + ": template", templ, c.darker(160), SeriesStyle::kDashed);
    input_ids << "base" + id << "template" + id;
    error_->setSeries("error" + id, r.label, err, c);
    error_ids << "error" + id;
  }
  tip_->finishFrame(tip_ids);
  inputs_->finishFrame(input_ids);
  error_->finishFrame(error_ids);
}

QStringList RunCharts::exportNames(const QString& stem, const QStringList& formats) {
  QStringList names;
  for (const char* chart : {"tip", "inputs", "error"}) {
    for (const QString& f : formats) names << stem + "_" + chart + "." + f;
  }
  return names;
}

bool RunCharts::exportAll(const QString& dir, const QString& stem, const QStringList& formats,
                          QString* error) {
  const std::pair<const char*, Plot*> plots[] = {
      {"tip", tip_.get()}, {"inputs", inputs_.get()}, {"error", error_.get()}};
  for (const auto& [name, plot] : plots) {
    for (const QString& f : formats) {
      const QString file = QDir(dir).filePath(stem + "_" + name + "." + f);
      if (!plot->exportTo(file, QSize(900, 600), error)) return false;
    }
  }
  return true;
}

bool renderRunPlots(const ChartRun& run, const QString& dir, const QString& stem,
                    QString* error) {
  RunCharts charts;
  charts.show({run});
  return charts.exportAll(dir, stem, {"png", "svg"}, error);
}

}  // namespace needlelab::ui
