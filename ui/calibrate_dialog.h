#pragma once

#include <QDialog>
#include <memory>
#include <optional>

#include "calibrate/calibrate.h"
#include "metatypes.h"
#include "plot/plot.h"

class QLabel;
namespace needlelab::ui {
class BackgroundJob;
}
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;

namespace needlelab::ui {

/// Fits the current phantom to measured insertions in the background: progress, cancel,
/// before/after plot and report, and Apply (an undoable edit of the window's phantom).
class CalibrateDialog : public QDialog {
  Q_OBJECT

 public:
  explicit CalibrateDialog(QWidget* parent = nullptr);
  ~CalibrateDialog() override;

  /// The phantom to start from (the window's current one).
  void setPhantom(const Phantom& phantom) { phantom_ = phantom; }
  void setDataFile(const QString& file);
  void setFitList(const QString& list);
  /// "squared", "huber:S" or "cauchy:S" (S in mm), as the command line's --loss.
  void setLoss(const QString& loss);
  /// Starts the fit; false (with message()) if the inputs are invalid.
  bool start();
  void cancel();
  [[nodiscard]] bool running() const;
  [[nodiscard]] const std::optional<CalibrationReport>& report() const { return report_; }
  [[nodiscard]] QString message() const;
  [[nodiscard]] Plot& plot() { return *plot_; }
  [[nodiscard]] QPushButton* applyButton() const { return apply_button_; }

 signals:
  /// The user accepted the fitted scene (targets and outlines are the caller's).
  void applyRequested(const needlelab::Phantom& calibrated, const QString& summary);

 private:
  void finished(std::optional<CalibrationReport> report, const QString& error);

  Phantom phantom_;
  QLineEdit* data_edit_ = nullptr;
  QLineEdit* fit_edit_ = nullptr;
  QLineEdit* loss_edit_ = nullptr;
  QPushButton *run_button_ = nullptr, *cancel_button_ = nullptr, *apply_button_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QPlainTextEdit* text_ = nullptr;
  std::unique_ptr<Plot> plot_;
  BackgroundJob* job_ = nullptr;
  std::optional<CalibrationReport> report_;
};

}  // namespace needlelab::ui
