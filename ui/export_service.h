#pragma once

#include <QObject>
#include <QSize>
#include <QString>
#include <QStringList>
#include <functional>
#include <memory>

#include "plot/plot.h"

class QProgressDialog;
class QWidget;

namespace needlelab::ui {

class BackgroundJob;
class Dialogs;
class Document;
class RunCharts;
class SimulationPresenter;
class SliceView;
class StudyPanel;

/// The window's six exports: the charts, the slice view, the plan report (PDF and CSV, made
/// on a background job with a progress dialog that can cancel), the live run's CSV, the
/// study table and the overlaid runs. Each writes atomically and returns false with the
/// reason; the *Interactive ones are the File menu's actions (they ask through the dialogs).
class ExportService : public QObject {
  Q_OBJECT

 public:
  /// The parts it exports from (the window's); `window` parents the dialogs.
  struct Sources {
    Document* doc = nullptr;
    SimulationPresenter* sim = nullptr;
    RunCharts* charts = nullptr;
    SliceView* slice = nullptr;
    StudyPanel* study = nullptr;
  };
  ExportService(Sources sources, QWidget* window, const std::unique_ptr<Dialogs>& dialogs);
  /// A plan report still simulating is dropped (its files are not written).
  ~ExportService() override;

  /// Chart files are <stem>_{tip,inputs,error,conditioning,limits}.<format>, laid out as
  /// `figure` says; existing ones are replaced only with `replace`.
  bool exportCharts(const QString& directory, const QString& stem, const QStringList& formats,
                    QString* error, bool replace = false, const FigureOptions& figure = {});
  /// The figure File → Export charts suggests: the last one chosen, at first 180 × 120 mm
  /// (a two-column figure) at 300 DPI with 8 pt type.
  [[nodiscard]] const FigureOptions& chartFigure() const { return chart_figure_; }
  /// The slice scene rendered at `size` (PNG at two device pixels per pixel, SVG, PDF).
  bool exportSlice(const QString& file, QString* error, QSize size = kSliceExportSize);
  static constexpr QSize kSliceExportSize{1200, 700};
  /// Starts the plan report: `file` (.pdf) and the same rows as CSV beside it (.csv), of the
  /// plan as it is now. Its runs go on reportJob() with a progress dialog that can cancel;
  /// when they end, the PDF and then the CSV are written (or a warning says why not). Asks
  /// before replacing an existing CSV. False with the reason if it cannot start.
  bool startPlanReport(const QString& file, QString* error);
  [[nodiscard]] BackgroundJob& reportJob() const { return *report_job_; }
  /// The live run's CSV and its metadata sidecar (<file>.meta.json).
  bool exportRunCsv(const QString& file, QString* error);
  /// The study's summary table (as summary.csv).
  bool exportStudyCsv(const QString& file, QString* error);
  /// Every run the charts overlay (kept runs of the shown target and the live run), one long
  /// table with the run's number and label first.
  bool exportOverlaidRunsCsv(const QString& file, QString* error);

  // The File menu's actions.
  void exportChartsInteractive();
  void exportSliceInteractive();
  void exportReportInteractive();
  void exportRunInteractive();
  void exportStudyInteractive();
  void exportOverlaidInteractive();

 signals:
  void message(const QString& text);

 private:
  /// Asks for a CSV file and writes it with `write`; says where, or warns why not.
  void exportCsvInteractive(const QString& title, const QString& what,
                            const std::function<bool(const QString&, QString*)>& write);

  Sources src_;
  QWidget* window_;
  const std::unique_ptr<Dialogs>& dialogs_;
  BackgroundJob* report_job_ = nullptr;
  QProgressDialog* report_progress_ = nullptr;  ///< Shown while reportJob() runs (made once).
  QString last_export_dir_;
  FigureOptions chart_figure_ = FigureOptions::paperFigure();
};

}  // namespace needlelab::ui
