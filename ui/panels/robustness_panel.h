#pragma once

#include <QWidget>
#include <memory>

#include "study/monte_carlo.h"

class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace needlelab::ui {

class BackgroundJob;
class Document;
class Plot;

/// The robustness lab: a Monte-Carlo study of the document's phantom (samples, seed, tissue
/// variation, sensor, filter, the hit metric's lesion radius and core length), run in the
/// background with progress and cancel; its summary per target × task × controller and box
/// plots of pass distance and effort per controller.
class RobustnessPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RobustnessPanel(Document* doc, QWidget* parent = nullptr);
  ~RobustnessPanel() override;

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
  [[nodiscard]] QLineEdit* variationField() const { return vary_; }
  [[nodiscard]] QComboBox* sensorField() const { return sensor_; }
  [[nodiscard]] QComboBox* filterField() const { return filter_; }
  [[nodiscard]] QLineEdit* controllersField() const { return controllers_; }
  [[nodiscard]] QLineEdit* targetsField() const { return targets_; }

 signals:
  void message(const QString& text);

 private:
  void showResult();
  void showBoxes();

  Document* doc_;
  BackgroundJob* job_ = nullptr;
  QSpinBox* samples_ = nullptr;
  QLineEdit *seed_ = nullptr, *vary_ = nullptr, *controllers_ = nullptr, *targets_ = nullptr;
  QComboBox *sensor_ = nullptr, *filter_ = nullptr, *tasks_ = nullptr;
  QDoubleSpinBox *radius_ = nullptr, *core_ = nullptr;
  QPushButton *start_ = nullptr, *cancel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QTableWidget* table_ = nullptr;
  QComboBox *box_quantity_ = nullptr, *box_task_ = nullptr;
  std::unique_ptr<Plot> plot_;
  MonteCarloResult result_;
  MonteCarloSpec spec_;
};

}  // namespace needlelab::ui
