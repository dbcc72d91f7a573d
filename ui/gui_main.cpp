#include "gui_main.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QImage>
#include <QLibraryInfo>
#include <QLocale>
#include <QTranslator>
#include <QThread>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "document.h"
#include "wait_for.h"
#include "exit_status.h"
#include "io/atomic_file.h"
#include "io/study_files.h"
#include "main_window.h"
#include "session_controller.h"
#include "simulation_presenter.h"
#include "render_file.h"
#include "run_charts.h"
#include "slice_view.h"
#include "theme.h"

namespace needlelab::ui {

namespace {

int g_argc = 1;
char g_name[] = "needlelab";
char* g_argv[] = {g_name, nullptr};

/// The running QApplication, or a new one (offscreen when headless).
std::unique_ptr<QApplication> ensureApp(int& argc, char** argv) {
  if (QApplication::instance()) return nullptr;
  selectPlatformForHeadless();
  auto app = std::make_unique<QApplication>(argc, argv);
  // What the command line renders (screenshots, charts, reports) writes numbers the same for
  // everyone: C, whatever the system's locale; the window's own locale comes with
  // installTranslations.
  QLocale::setDefault(QLocale::c());
  QApplication::setApplicationName("NeedleLab");
  QApplication::setOrganizationName("NeedleLab");
  QApplication::setApplicationVersion(NEEDLELAB_VERSION);
  return app;
}

/// Opens a phantom or, if given, a session file in the window.
bool openInto(MainWindow& w, const std::string& phantom, const std::string& session, QString* err) {
  return session.empty() ? w.sessions().loadPhantomFile(QString::fromStdString(phantom), err)
                         : w.sessions().openSession(QString::fromStdString(session), err);
}

/// The translators installed by installTranslations (NeedleLab's, Qt's), owned by the application.
QList<QTranslator*>& installedTranslators() {
  static QList<QTranslator*> list;
  return list;
}

}  // namespace

QString installTranslations(const QString& lang) {
  QString name = lang;
  if (name.isEmpty()) name = qEnvironmentVariable("NEEDLELAB_LANG");
  QLocale locale = name.isEmpty() ? QLocale::system() : QLocale(name);
  // Numbers as the locale writes them, without group separators (a depth of 1234.5 mm, not
  // 1.234,5 mm, reads as one number in a narrow cell).
  locale.setNumberOptions(QLocale::OmitGroupSeparator);
  QLocale::setDefault(locale);
  for (QTranslator* t : installedTranslators()) {
    QCoreApplication::removeTranslator(t);
    delete t;
  }
  installedTranslators().clear();
  if (locale.language() == QLocale::C || locale.language() == QLocale::English) return locale.name();
  const auto install = [&locale](const QString& file, const QString& dir) {
    auto* t = new QTranslator(QCoreApplication::instance());
    if (t->load(locale, file, "_", dir)) {
      QCoreApplication::installTranslator(t);
      installedTranslators().append(t);
    } else {
      delete t;
    }
  };
  install("qtbase", QLibraryInfo::path(QLibraryInfo::TranslationsPath));
  install("needlelab", ":/i18n");
  return locale.name();
}

std::unique_ptr<QApplication> headlessApplication() { return ensureApp(g_argc, g_argv); }

void selectPlatformForHeadless() {
  if (!qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) return;
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
}

int runGui(int argc, char** argv, const std::string& phantom_file, const std::string& session_file) {
  auto app = ensureApp(argc, argv);
  // The window in the user's language (the command line's renders stay in English: the
  // pictures and files they write do not depend on who made them).
  installTranslations();
  applyThemeOverride();  // NEEDLELAB_THEME=dark|light
  MainWindow w;
  QString err;
  if (!openInto(w, phantom_file, session_file, &err)) {
    std::cerr << "needlelab: " << err.toStdString() << '\n';
    return 2;
  }
  w.show();
  w.sliceView()->fitAll();
  w.sessions().offerRecovery();  // the work of a window that crashed or was killed
  return QApplication::exec();
}

int runScreenshot(int argc, char** argv, const ScreenshotRequest& r) {
  const std::string& phantom = r.phantom;
  const std::string& session = r.session;
  const std::string& out = r.out;
  const int steps = r.steps;
  const int width = r.width, height = r.height;
  auto app = ensureApp(argc, argv);
  applyThemeOverride();
  MainWindow w;
  QString err;
  if (!openInto(w, phantom, session, &err)) {
    std::cerr << "needlelab screenshot: " << err.toStdString() << '\n';
    return 2;
  }
  // --entry: the plans' entry instead of the file's.
  if (const std::optional<EntryMode> entry = parseEntryMode(r.entry);
      entry && w.phantom().planning.entry != *entry) {
    Phantom p = w.phantom();
    p.planning.entry = *entry;
    if (!w.document().editPhantom(p, "--entry", Document::kKeepSelection, &err)) {
      std::cerr << "needlelab screenshot: " << err.toStdString() << '\n';
      return 2;
    }
  }
  // The slice image under the plan is an input too: never written over.
  if (const std::optional<BackgroundImage>& b = w.phantom().background) {
    try {
      checkOutputSpareInputs("--out", out, {{"the slice image", b->file}});
    } catch (const std::invalid_argument& e) {
      std::cerr << "needlelab screenshot: " << e.what() << '\n';
      return 2;
    }
  }
  // A slice image that cannot be read (absent, cut, a compression no codec here decodes) is
  // refused: a picture without it is not the plan that was asked for.
  if (const QString& why = w.sliceView()->backgroundError(); !why.isEmpty()) {
    std::cerr << "needlelab screenshot: the slice image cannot be shown: " << why.toStdString()
              << " (nothing written)\n";
    return 2;
  }
  w.resize(width, height);
  w.show();
  // A picture of a plan that could not be made, or of steps not taken, is not what was asked
  // for: say why and exit 3.
  const auto failed = [&](const QString& why) {
    std::cerr << "needlelab screenshot: " << why.toStdString() << '\n';
    return kExitNotConverged;
  };
  if (steps > 0 && w.selectedTarget() < 0) return failed("no target is selected: there is nothing to step");
  waitFor([&] {
    return w.simulation().lastSnapshot().has_plan || w.selectedTarget() < 0 || !w.simulation().simulationFailure().isEmpty();
  }, 60000);
  if (!w.simulation().simulationFailure().isEmpty()) return failed("cannot plan: " + w.simulation().simulationFailure());
  if (w.selectedTarget() >= 0 && !w.simulation().lastSnapshot().has_plan) return failed("planning did not finish in 60 s");
  for (int i = 0; i < steps; ++i) w.simulation().step();
  waitFor([&] {
    return static_cast<int>(w.simulation().liveSteps().size()) >= steps || w.simulation().lastSnapshot().stop != StopReason::kRunning ||
           !w.simulation().simulationFailure().isEmpty();
  }, 120000);
  if (!w.simulation().simulationFailure().isEmpty()) return failed("cannot step: " + w.simulation().simulationFailure());
  if (static_cast<int>(w.simulation().liveSteps().size()) < steps && w.simulation().lastSnapshot().stop == StopReason::kRunning) {
    return failed(QString("only %1 of %2 steps were made in 120 s").arg(w.simulation().liveSteps().size()).arg(steps));
  }
  w.simulation().renderFrame();
  w.sliceView()->fitAll();
  QApplication::processEvents();
  const QImage image = w.grab().toImage();
  QString write_error;
  if (!saveBytes(QString::fromStdString(out), pngBytes(image), &write_error)) {
    std::cerr << "needlelab screenshot: " << write_error.toStdString() << '\n';
    return 2;
  }
  std::cout << "screenshot written to " << out << " (" << image.width() << "x" << image.height() << ")\n";
  return 0;
}

int runPlot(int argc, char** argv, const PlotRequest& r) {
  auto app = ensureApp(argc, argv);
  const auto refuse = [](const QString& why) {
    std::cerr << "needlelab plot: " << why.toStdString() << '\n';
    return kExitUsage;
  };
  FigureOptions figure;
  QString err;
  if (!parseFigureSize(QString::fromStdString(r.size), &figure, &err)) return refuse("--size: " + err);
  figure.dpi = r.dpi;
  figure.font_pt = r.font_pt;
  figure.legend = r.legend;
  figure.background = r.background;
  if (const QString why = figure.problem(); !why.isEmpty()) {
    // Named by the option that set it.
    const QString option = why.startsWith("resolution") ? "--dpi" : why.startsWith("font size") ? "--font-pt" : "--size";
    return refuse(option + ": " + why);
  }
  RunCharts charts;
  if (!charts.chart(QString::fromStdString(r.chart))) {
    return refuse(QString("--chart: unknown chart '%1' (accepted: %2, cond)")
                      .arg(QString::fromStdString(r.chart), RunCharts::chartNames().join(", ")));
  }
  // The runs as the window overlays them; what their names share goes into the title.
  std::vector<ChartRun> runs;
  for (const RunTrace& t : r.runs) {
    ChartRun c = chartRunOf(t);
    for (const StepRecord& s : t.steps) {  // the desired tip of each step: the plan as it was followed
      if (c.desired_path.empty() || c.desired_path.back() != s.y_desired) c.desired_path.push_back(s.y_desired);
    }
    runs.push_back(std::move(c));
  }
  QStringList shared = runs.empty() ? QStringList() : runs.front().label.split(" · ");
  for (const ChartRun& c : runs) {
    const QStringList parts = c.label.split(" · ");
    int k = 0;
    while (k < shared.size() && k < parts.size() && parts[k] == shared[k]) ++k;
    shared = shared.mid(0, k);
  }
  if (runs.size() > 1 && !shared.isEmpty()) {
    charts.show(runs, shared.join(" · "));
  } else {
    charts.show(runs, runs.size() == 1 ? runs.front().label : QString());
  }
  const QString out = QString::fromStdString(r.out);
  if (!charts.chart(QString::fromStdString(r.chart))->exportFigure(out, figure, &err)) return refuse(err);
  // The size written: the figure's layout grid (1/144 in) rounds it by up to 0.1 mm.
  const QSizeF mm = QSizeF(figure.units()) / FigureOptions::kFigureUnitsPerInch * 25.4;
  const QString format = QFileInfo(out).suffix().toLower();
  std::cout << "plot written to " << r.out << " (" << QString::number(mm.width(), 'f', 1).toStdString() << " x "
            << QString::number(mm.height(), 'f', 1).toStdString() << " mm";
  if (format == "png") std::cout << ", " << figure.pngPixels().width() << "x" << figure.pngPixels().height() << " px";
  std::cout << ")\n";
  return kExitOk;
}

bool renderStudyPlots(const std::vector<RunResult>& results, const std::string& dir, std::string* error) {
  auto app = ensureApp(g_argc, g_argv);
  const QString plots = QDir(QString::fromStdString(dir)).filePath("plots");
  if (!QDir().mkpath(plots)) {
    if (error) *error = plots.toStdString() + ": cannot create directory";
    return false;
  }
  for (const RunResult& r : results) {
    const ChartRun c = chartRunOf(r, QString::fromStdString(r.controller), true);
    QString err;
    if (!renderRunPlots(c, plots, QString::fromStdString(runFileStem(r)), &err)) {
      if (error) *error = err.toStdString();
      return false;
    }
  }
  return true;
}

}  // namespace needlelab::ui

#include "calibrate/calibrate.h"
#include "plan_report_pdf.h"
#include "plot/plot.h"

namespace needlelab::ui {

void showCalibration(Plot& plot, const CalibrationReport& report) {
  plot.setTitle("Measured against simulated deflection");
  plot.setAxisTitles("position along x [mm] (tip depth or shape point)", "deflection y [mm]");
  QVector<QPointF> measured, before, after;
  std::vector<ResidualRow> rows = report.rows;
  std::stable_sort(rows.begin(), rows.end(), [](const ResidualRow& a, const ResidualRow& b) { return a.x_mm < b.x_mm; });
  for (const ResidualRow& r : rows) {
    measured.append({r.x_mm, r.measured_mm});
    before.append({r.x_mm, r.simulated_before_mm});
    after.append({r.x_mm, r.simulated_after_mm});
  }
  plot.setSeries("measured", "measured", measured, QColor(0, 0, 0), SeriesStyle::kMarkers);
  plot.setSeries("before", "simulated, before", before, QColor(214, 39, 40), SeriesStyle::kDashed);
  plot.setSeries("after", "simulated, calibrated", after, QColor(31, 119, 180));
  plot.finishFrame({"measured", "before", "after"});
}

bool renderCalibrationPlot(const CalibrationReport& report, const std::string& dir, std::string* error) {
  auto app = ensureApp(g_argc, g_argv);
  auto plot = makePlot();
  showCalibration(*plot, report);
  for (const char* ext : {"png", "svg"}) {
    QString err;
    if (!plot->exportTo(QDir(QString::fromStdString(dir)).filePath(QString("calibration.") + ext), QSize(900, 600), &err)) {
      if (error) *error = err.toStdString();
      return false;
    }
  }
  return true;
}

bool renderPlanReport(const PlanReport& report, const Phantom& phantom, const std::string& source,
                      std::string* pdf, std::string* error) {
  auto app = ensureApp(g_argc, g_argv);
  QString err;
  QByteArray bytes;
  if (!planReportPdf(report, phantom, QString::fromStdString(source), &bytes, &err)) {
    if (error) *error = err.toStdString();
    return false;
  }
  pdf->assign(bytes.constData(), static_cast<std::size_t>(bytes.size()));
  return true;
}

}  // namespace needlelab::ui
