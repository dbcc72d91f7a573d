#pragma once

#include "plot/plot.h"

#include <QWidget>
#include <memory>

#include "study/monte_carlo.h"

class QComboBox;
class QGridLayout;
class QDoubleSpinBox;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace needlelab::ui {

class BackgroundJob;
class Dialogs;
class Document;
class PickList;
class Plot;

/// The robustness lab: a Monte-Carlo study of the document's phantom (samples, seed, tissue
/// variation, sensor, filter, the hit metric's lesion radius and core length), run in the
/// background with progress and cancel; its summary per target × task × controller, and one
/// plot of it: box plots of pass distance or effort per controller, or the pass-distance
/// histogram of one target per controller; the plot shown can be exported (PNG, SVG, PDF).
class RobustnessPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RobustnessPanel(Document* doc, QWidget* parent = nullptr);
  ~RobustnessPanel() override;

  /// The window's questions (its unique_ptr, which tests may replace); until set, Qt's own.
  void setDialogs(const std::unique_ptr<Dialogs>& dialogs) { dialogs_ = &dialogs; }
  /// Asks for a file and writes the plot shown to it, in the format of its suffix; false if
  /// cancelled, refused or failed (the reason in a warning).
  bool exportPlot();

  /// What the plot shows.
  enum class View { kBoxes, kHistogram };

  /// The campaign the fields describe; false with a message naming the field if one is bad.
  bool campaign(MonteCarloSpec& spec, QString* error) const;
  bool start();
  void cancel();
  [[nodiscard]] bool running() const;
  [[nodiscard]] const MonteCarloResult& result() const { return result_; }
  [[nodiscard]] QTableWidget* table() const { return table_; }
  [[nodiscard]] Plot& plot() { return *plot_; }
  [[nodiscard]] BackgroundJob& job() const { return *job_; }
  // The fields, for tests.
  [[nodiscard]] QSpinBox* samplesField() const { return samples_; }
  [[nodiscard]] PickList* variationField() const { return vary_; }
  [[nodiscard]] PickList* sensorField() const { return sensor_; }
  [[nodiscard]] QComboBox* filterField() const { return filter_; }
  [[nodiscard]] PickList* controllersField() const { return controllers_; }
  [[nodiscard]] QLineEdit* targetsField() const { return targets_; }
  [[nodiscard]] QComboBox* tasksField() const { return tasks_; }
  [[nodiscard]] QPushButton* startButton() const { return start_; }
  [[nodiscard]] QPushButton* exportButton() const { return export_; }
  [[nodiscard]] QComboBox* viewField() const { return view_; }
  [[nodiscard]] QComboBox* taskField() const { return show_task_; }
  /// The histogram's target (its id as item data).
  [[nodiscard]] QComboBox* histogramTargetField() const { return hist_target_; }

 signals:
  void message(const QString& text);

 private:
  void showResult();
  void showTable();
  void resultsChanged();
  /// The summary table's rows of a campaign, as the session keeps them.
  [[nodiscard]] static std::vector<CampaignResultRow> rowsOf(const MonteCarloResult& result);
  void showPlot();
  /// Adds a labelled field at (row, pair) of the grid of fields, two pairs to a row; the
  /// field spans `columns` grid columns.
  void addField(QGridLayout* grid, int row, int pair, const QString& label, QWidget* field, int columns = 1);

  Document* doc_;
  BackgroundJob* job_ = nullptr;
  QSpinBox* samples_ = nullptr;
  QLineEdit *seed_ = nullptr, *targets_ = nullptr;
  PickList *controllers_ = nullptr, *vary_ = nullptr, *sensor_ = nullptr;
  QComboBox *filter_ = nullptr, *tasks_ = nullptr;
  QDoubleSpinBox *radius_ = nullptr, *core_ = nullptr;
  QPushButton *start_ = nullptr, *cancel_ = nullptr, *export_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QTableWidget* table_ = nullptr;
  QComboBox *view_ = nullptr, *box_quantity_ = nullptr, *show_task_ = nullptr, *hist_target_ = nullptr;
  std::unique_ptr<Plot> plot_;
  std::unique_ptr<Dialogs> own_dialogs_;
  const std::unique_ptr<Dialogs>* dialogs_ = &own_dialogs_;
  QString last_export_dir_;
  /// The figure Export plot… suggests: the last one chosen, at first 180 × 120 mm at 300 DPI.
  FigureOptions figure_ = FigureOptions::paperFigure();
  MonteCarloResult result_;
  MonteCarloSpec spec_;
};

}  // namespace needlelab::ui
