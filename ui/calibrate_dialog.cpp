#include "calibrate_dialog.h"

#include <QFileDialog>
#include <QFormLayout>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QVBoxLayout>

#include <algorithm>

#include "background_job.h"
#include "gui_main.h"
#include "io/calibration_report.h"
#include "io/measurements_csv.h"

namespace needlelab::ui {

CalibrateDialog::CalibrateDialog(QWidget* parent)
    : QDialog(parent), plot_(makePlot(this)), job_(new BackgroundJob(this)) {
  setWindowTitle(tr("Calibrate phantom to measurements"));
  // The content scrolls inside the dialog, so that the dialog fits a laptop's screen.
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea;
  scroll->setObjectName("calibrate_scroll");
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* content = new QWidget;
  scroll->setWidget(content);
  outer->addWidget(scroll);
  auto* layout = new QVBoxLayout(content);
  auto* form = new QFormLayout;
  auto* data_row = new QHBoxLayout;
  data_edit_ = new QLineEdit;
  auto* browse = new QPushButton(tr("Browse…"));
  data_row->addWidget(data_edit_);
  data_row->addWidget(browse);
  form->addRow(tr("Measurements (CSV)"), data_row);
  fit_edit_ = new QLineEdit("bevel,mu-scale");
  fit_edit_->setToolTip(tr("bevel, mu-scale, mu:LAYER, alpha:LAYER"));
  form->addRow(tr("Fit"), fit_edit_);
  loss_edit_ = new QLineEdit("squared");
  loss_edit_->setObjectName("calibrate_loss");
  loss_edit_->setToolTip(tr("squared (least squares), huber:S or cauchy:S with S in mm: measurements "
                         "off by more than S count less, so that an outlier does not pull the fit"));
  form->addRow(tr("Loss"), loss_edit_);
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout;
  run_button_ = new QPushButton(tr("Fit"));
  cancel_button_ = new QPushButton(tr("Cancel"));
  apply_button_ = new QPushButton(tr("Apply to phantom"));
  cancel_button_->setEnabled(false);
  apply_button_->setEnabled(false);
  progress_ = new QProgressBar;
  progress_->setRange(0, CalibrationOptions{}.max_iterations);
  progress_->setValue(0);
  for (QWidget* w : std::initializer_list<QWidget*>{run_button_, cancel_button_, apply_button_, progress_}) buttons->addWidget(w);
  layout->addLayout(buttons);
  status_ = new QLabel;
  layout->addWidget(status_);
  plot_->widget()->setMinimumHeight(320);
  layout->addWidget(plot_->widget());
  text_ = new QPlainTextEdit;
  text_->setReadOnly(true);
  QFont mono("monospace");
  mono.setStyleHint(QFont::Monospace);
  text_->setFont(mono);
  layout->addWidget(text_);
  // At most 85 % of the screen's available height (its title bar and the task bar stay clear).
  const QScreen* screen = parent ? parent->screen() : QGuiApplication::primaryScreen();
  const QRect available = screen ? screen->availableGeometry() : QRect(0, 0, 1280, 800);
  resize(std::min(900, available.width() * 9 / 10), std::min(800, available.height() * 85 / 100));

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Measurements"), {}, "CSV (*.csv)");
    if (!f.isEmpty()) data_edit_->setText(f);
  });
  connect(run_button_, &QPushButton::clicked, this, [this] { start(); });
  connect(job_, &BackgroundJob::progressed, this, [this](int iteration, int, const QString& text) {
    progress_->setValue(iteration);
    status_->setText(text);
  });
  connect(cancel_button_, &QPushButton::clicked, this, [this] { cancel(); });
  connect(apply_button_, &QPushButton::clicked, this, [this] {
    if (!report_) return;
    QString summary;
    for (const ParameterEstimate& p : report_->parameters) {
      summary += QString("%1 = %2 ").arg(QString::fromStdString(p.name)).arg(p.value, 0, 'g', 4);
    }
    emit applyRequested(report_->calibrated, tr("calibrate: %1").arg(summary.trimmed()));
  });
}

CalibrateDialog::~CalibrateDialog() = default;

void CalibrateDialog::cancel() { job_->cancel(); }
bool CalibrateDialog::running() const { return job_->running(); }

void CalibrateDialog::setDataFile(const QString& file) { data_edit_->setText(file); }
void CalibrateDialog::setFitList(const QString& list) { fit_edit_->setText(list); }
void CalibrateDialog::setLoss(const QString& loss) { loss_edit_->setText(loss); }
QString CalibrateDialog::message() const { return status_->text(); }

bool CalibrateDialog::start() {
  if (running()) return false;
  MeasurementSet measurements;
  std::vector<FitParameter> fit;
  CalibrationLoss loss;
  try {
    measurements = loadMeasurements(data_edit_->text().toStdString(), phantom_.scene);
    fit = parseFitList(fit_edit_->text().toStdString(), phantom_.scene);
    loss = parseCalibrationLoss(loss_edit_->text().trimmed().toStdString());
  } catch (const std::exception& e) {
    status_->setText(tr("cannot fit: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  report_.reset();
  apply_button_->setEnabled(false);
  run_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  progress_->setValue(0);
  status_->setText(tr("fitting…"));
  auto result = std::make_shared<std::optional<CalibrationReport>>();
  const Phantom phantom = phantom_;
  return job_->start(
      [phantom, measurements, fit, loss, result](const JobControl& control) {
        CalibrationOptions options;
        options.loss = loss;
        options.progress = [&control](int iteration, double rms) {
          control.progress(iteration, 0,
                           tr("iteration %1, residual RMS %2 mm").arg(iteration).arg(QLocale().toString(rms, 'f', 4)));
          return !control.cancelled();
        };
        *result = calibrate(phantom, measurements, fit, options);
      },
      [this, result](const QString& error) { finished(std::move(*result), error); });
}

void CalibrateDialog::finished(std::optional<CalibrationReport> report, const QString& error) {
  run_button_->setEnabled(true);
  cancel_button_->setEnabled(false);
  if (!report) {
    status_->setText(tr("fit failed: %1").arg(error));
    return;
  }
  report_ = std::move(report);
  if (report_->converged) progress_->setValue(progress_->maximum());  // done, whatever the count
  showCalibration(*plot_, *report_);
  text_->setPlainText(QString::fromStdString(calibrationReportText(*report_)));
  status_->setText(QString::fromStdString(report_->stop_reason) +
                   tr(": residual RMS %1 → %2 mm").arg(QLocale().toString(report_->rms_before_mm, 'f', 4), QLocale().toString(report_->rms_after_mm, 'f', 4)));
  apply_button_->setEnabled(!report_->cancelled && !report_->failed);
}

}  // namespace needlelab::ui
