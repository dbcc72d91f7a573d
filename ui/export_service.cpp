#include "export_service.h"

#include <QDir>
#include <QFileInfo>
#include <QPainter>
#include <QProgressDialog>
#include <memory>

#include "background_job.h"
#include "dialogs.h"
#include "document.h"
#include "io/atomic_file.h"
#include "io/plan_report_csv.h"
#include "io/study_files.h"
#include "panels/study_panel.h"
#include "plan_report_pdf.h"
#include "render_file.h"
#include "run_charts.h"
#include "simulation_presenter.h"
#include "slice_view.h"
#include "study/plan_report.h"

namespace needlelab::ui {

ExportService::ExportService(Sources sources, QWidget* window, const std::unique_ptr<Dialogs>& dialogs)
    : src_(sources), window_(window), dialogs_(dialogs), report_job_(new BackgroundJob(this)) {}

ExportService::~ExportService() { report_job_->cancel(); }

// ---------------------------------------------------------------------------------------
// Charts and the slice view

bool ExportService::exportCharts(const QString& directory, const QString& stem, const QStringList& formats,
                                 QString* error, bool replace, const FigureOptions& figure) {
  src_.sim->renderFrame();
  if (!replace) {
    QStringList existing;
    for (const QString& name : RunCharts::exportNames(stem, formats)) {
      if (QFileInfo::exists(QDir(directory).filePath(name))) existing << name;
    }
    if (!existing.isEmpty()) {
      if (error) *error = "not replaced: " + existing.join(", ") + " exist in " + directory;
      return false;
    }
  }
  return src_.charts->exportFigures(directory, stem, formats, figure, error);
}

void ExportService::exportChartsInteractive() {
  // One file name gives the stem and the format: <stem>_tip.png, <stem>_inputs.png, ...
  const SimSnapshot& snap = src_.sim->lastSnapshot();
  QString suggested = snap.has_plan ? QString("target%1_%2_%3")
                                          .arg(snap.plan.target.id)
                                          .arg(taskName(snap.task))
                                          .arg(QString::fromStdString(snap.settings.name))
                                    : QString("charts");
  if (!last_export_dir_.isEmpty()) suggested = QDir(last_export_dir_).filePath(suggested);
  const QString f = dialogs_->saveFile(window_, tr("Export charts (the name of the tip chart; the others follow)"),
                                       suggested, "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)");
  if (f.isEmpty()) return;
  const QFileInfo info(f);
  const QString dir = info.absolutePath();
  QString stem = info.completeBaseName();
  if (stem.endsWith("_tip")) stem.chop(4);
  const QStringList formats = {info.suffix().toLower()};
  FigureOptions figure = chart_figure_;
  if (!dialogs_->chooseFigure(window_, tr("Export charts: the figure"), &figure)) return;
  chart_figure_ = figure;
  QString err;
  bool ok = exportCharts(dir, stem, formats, &err, false, figure);
  if (!ok && err.startsWith("not replaced") &&
      dialogs_->confirm(window_, tr("Export charts"), tr("%1. Replace them?").arg(err.mid(QString("not replaced: ").size())))) {
    ok = exportCharts(dir, stem, formats, &err, true, figure);
  }
  last_export_dir_ = dir;
  if (ok) {
    emit message(tr("charts written to %1 in %2").arg(RunCharts::exportNames(stem, formats).join(", "), dir));
  } else {
    emit message(tr("charts not exported: %1").arg(err));
  }
}

bool ExportService::exportSlice(const QString& file, QString* error, QSize size) {
  src_.sim->renderFrame();
  // PNG at two device pixels per screen pixel: sharp in print and on high-density screens;
  // SVG in CSS pixels, so that browsers and editors open it at `size`.
  RenderOptions options;
  options.png_pixel_ratio = 2.0;
  options.svg_resolution = 96;
  options.title = "NeedleLab slice";
  return renderToFile(file, size, [&](QPainter& p) { src_.slice->renderScene(&p, size); }, error, options);
}

// ---------------------------------------------------------------------------------------
// The plan report

bool ExportService::startPlanReport(const QString& file, QString* error) {
  if (report_job_->running()) {
    if (error) *error = tr("a plan report is being made: wait for it or cancel it");
    return false;
  }
  QString pdf = file;
  if (QFileInfo(pdf).suffix().toLower() != "pdf") pdf += ".pdf";
  const QString csv = QFileInfo(pdf).path() + "/" + QFileInfo(pdf).completeBaseName() + ".csv";
  // The file dialog asked about the PDF; the CSV beside it is this action's own choice.
  if (QFileInfo::exists(csv) &&
      !dialogs_->confirm(window_, tr("Export plan report"),
                         tr("%1 already exists beside the report. Replace it?").arg(QFileInfo(csv).fileName()))) {
    emit message(tr("plan report not written: %1 kept").arg(csv));
    return true;
  }
  // The plan as it is now: the document's phantom and controller, the window's margin.
  auto phantom = std::make_shared<const Phantom>(src_.doc->phantom());
  const ControllerSettings controller = src_.doc->controller();  // every setting, as the window runs it
  const double margin = src_.sim->organMarginMm();
  const QString source = src_.doc->filePath().isEmpty() ? "(unsaved plan)" : src_.doc->filePath();
  auto report = std::make_shared<PlanReport>();
  // One dialog for the window's life: a modal progress dialog's setValue processes events,
  // in which the job can finish, so deleting the dialog when it does freed it under its own
  // setValue (ASan saw it). Progress that arrives after the job ended is dropped.
  if (!report_progress_) {
    report_progress_ = new QProgressDialog(window_);
    report_progress_->setWindowTitle(tr("Export plan report"));
    report_progress_->setCancelButtonText(tr("Cancel"));
    report_progress_->setWindowModality(Qt::WindowModal);
    report_progress_->reset();  // not shown until a report starts
    connect(report_progress_, &QProgressDialog::canceled, report_job_, &BackgroundJob::cancel);
    connect(report_job_, &BackgroundJob::progressed, report_progress_, [this](int done, int total) {
      if (!report_job_->running()) return;
      report_progress_->setMaximum(total);
      report_progress_->setLabelText(
          tr("Simulating the plan report: %1 of %2 plans and runs").arg(done).arg(total));
      report_progress_->setValue(done);
    });
  }
  report_progress_->setRange(0, 0);
  report_progress_->setLabelText(tr("Simulating the plan report…"));
  report_progress_->setMinimumDuration(500);
  report_progress_->setValue(0);  // from now: shown if the report takes longer than that
  report_job_->start(
      [phantom, controller, margin, report](const JobControl& control) {
        *report = makePlanReport(
            *phantom, controller, margin, 0, [&control](int done, int total) { control.progress(done, total); },
            control.cancelFlag());
      },
      [this, phantom, report, source, pdf, csv](const QString& failure) {
        // Closed now: a dialog left short of its maximum (a failure or a cancel) would stay up
        // behind the warning.
        report_progress_->reset();
        report_progress_->hide();
        if (report_job_->cancelled()) {
          emit message(tr("plan report cancelled: nothing written"));
          return;
        }
        QString why = failure.isEmpty() ? QString() : tr("plan report: %1").arg(failure);
        // The PDF and its CSV together: both replaced, or neither.
        QByteArray bytes;
        if (why.isEmpty() && planReportPdf(*report, *phantom, source, &bytes, &why)) {
          try {
            const std::string table = planReportCsv(*report);
            const FileContent files[] = {{pdf.toStdString(), std::string_view(bytes.constData(), bytes.size())},
                                         {csv.toStdString(), table}};
            writeFilesAtomically(files);
            emit message(tr("plan report written to %1 and %2").arg(pdf, csv));
            return;
          } catch (const std::exception& e) {
            why = tr("plan report: %1").arg(QString::fromUtf8(e.what()));
          }
        }
        emit message(why);
        dialogs_->warn(window_, tr("Export plan report"), why);
      });
  return true;
}

// ---------------------------------------------------------------------------------------
// Tables (CSV)

bool ExportService::exportRunCsv(const QString& file, QString* error) {
  if (!src_.sim->lastSnapshot().has_plan) {
    if (error) *error = tr("no run to export: select a target first");
    return false;
  }
  try {
    writeRunFiles(src_.sim->liveResult(), file.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool ExportService::exportStudyCsv(const QString& file, QString* error) {
  if (src_.study->results().empty()) {
    if (error) {
      *error = src_.doc->session().study.empty()
                   ? tr("no study to export: run it first (Run ▸ Run the biopsy-target study)")
                   : tr("the session keeps the study's table, not its runs: run the study again "
                        "to export it (Run ▸ Run the biopsy-target study)");
    }
    return false;
  }
  try {
    writeFileAtomically(file.toStdString(), studySummaryCsv(src_.study->results()));
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool ExportService::exportOverlaidRunsCsv(const QString& file, QString* error) {
  // The kept runs of the shown target and the live one, as the charts overlay them: one
  // long table with the run's label in the first column.
  const SimSnapshot& snap = src_.sim->lastSnapshot();
  if (!snap.has_plan) {
    if (error) *error = tr("no runs to export: select a target first");
    return false;
  }
  std::vector<RunResult> runs;
  const NeedleModel model(src_.doc->phantom().scene);
  for (const RunTrace& t : src_.doc->keptRuns()) {
    if (t.target_id != snap.plan.target.id) continue;
    runs.push_back(resultOf(t, snap.plan, t.label, &model));  // under its label for people
  }
  if (!src_.sim->liveRun().steps.empty()) {
    runs.push_back(src_.sim->liveResult());
    runs.back().controller = src_.sim->liveRun().label.toStdString();
  }
  if (runs.empty()) {
    if (error) *error = tr("no runs to export: step or run a controller first");
    return false;
  }
  std::string out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string csv = runStepsCsv(runs[i]);
    std::size_t line_start = 0;
    bool header = true;
    const std::string label = "\"" + runs[i].controller + "\"";
    while (line_start < csv.size()) {
      const std::size_t end = csv.find('\n', line_start);
      const std::string line = csv.substr(line_start, end - line_start);
      if (header) {
        if (i == 0) out += "run,label," + line + "\n";
      } else {
        out += std::to_string(i) + "," + label + "," + line + "\n";
      }
      header = false;
      line_start = end + 1;
    }
  }
  try {
    writeFileAtomically(file.toStdString(), out);
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------
// The File menu's actions

void ExportService::exportSliceInteractive() {
  const QString f = dialogs_->saveFile(window_, tr("Export slice"), last_export_dir_,
                                       "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)");
  if (f.isEmpty()) return;
  const QSize size = dialogs_->chooseSize(window_, tr("Slice image size"), kSliceExportSize);
  if (size.isEmpty()) return;
  QString err;
  if (!exportSlice(f, &err, size)) {
    dialogs_->warn(window_, tr("Export"), err);
  } else {
    emit message(tr("slice written to %1").arg(f));
  }
}

void ExportService::exportReportInteractive() {
  const QString f = dialogs_->saveFile(window_, tr("Export plan report"), last_export_dir_, "PDF (*.pdf)");
  if (f.isEmpty()) return;
  QString err;
  if (!startPlanReport(f, &err)) dialogs_->warn(window_, tr("Export"), err);
}

void ExportService::exportCsvInteractive(const QString& title, const QString& what,
                                         const std::function<bool(const QString&, QString*)>& write) {
  const QString f = dialogs_->saveFile(window_, title, last_export_dir_, "CSV (*.csv)");
  QString err;
  if (f.isEmpty()) return;
  if (!write(f, &err)) {
    dialogs_->warn(window_, tr("Export"), err);
  } else {
    emit message(tr("%1 written to %2").arg(what, f));
  }
}

void ExportService::exportRunInteractive() {
  exportCsvInteractive(tr("Export run"), tr("run data"), [this](const QString& f, QString* e) { return exportRunCsv(f, e); });
}

void ExportService::exportStudyInteractive() {
  exportCsvInteractive(tr("Export study table"), tr("study table"),
                       [this](const QString& f, QString* e) { return exportStudyCsv(f, e); });
}

void ExportService::exportOverlaidInteractive() {
  exportCsvInteractive(tr("Export overlaid runs"), tr("overlaid runs"),
                       [this](const QString& f, QString* e) { return exportOverlaidRunsCsv(f, e); });
}

}  // namespace needlelab::ui
