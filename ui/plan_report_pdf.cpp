#include "plan_report_pdf.h"

#include <QDateTime>
#include <QImage>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QBuffer>
#include <QTextDocument>
#include <QUrl>

#include "control/registry.h"
#include "slice_view.h"
#include "version.h"

namespace needlelab::ui {

namespace {

QString num(double v, int decimals) { return QString::number(v, 'f', decimals); }

QString esc(const std::string& s) { return QString::fromStdString(s).toHtmlEscaped(); }

/// The slice with every target (labels, template, organs), as the window draws it.
QImage sliceImage(const Phantom& phantom, const PlanReport& report, QString* image_error) {
  SliceView view;
  view.setPhantom(phantom);
  *image_error = view.backgroundError();
  QMap<int, TargetInfo> info;
  for (const PlanReportRow& r : report.rows) {
    QStringList warnings;
    for (const std::string& w : r.check.warnings) warnings << QString::fromStdString(w);
    info[r.target.id] = {r.check.y_entry_mm, QString::fromStdString(templateHoleName(r.check.hole)), warnings};
  }
  view.setTargetInfo(info);
  // Drawn at about screen size, so that the slice's labels print at a readable size.
  QImage image(QSize(1000, 430), QImage::Format_ARGB32);
  image.fill(Qt::white);
  QPainter painter(&image);
  view.renderScene(&painter, image.size());
  return image;
}

QString runCells(const RunResult& r) {
  if (r.steps == 0 && r.stop == StopReason::kRunning) return "<td>–</td><td>–</td><td>–</td>";
  const QString failed = r.success() ? QString() : QString("<br><i>%1</i>").arg(stopReasonName(r.stop));
  return QString("<td align=right>%1 / %2%3</td><td align=right>%4</td><td align=right>%5</td>")
      .arg(num(r.effort.p_base, 2), num(r.effort.p_template, 2), failed, num(r.min_stretch, 3))
      .arg(r.steps);
}

QString html(const PlanReport& report, const Phantom& phantom, const QString& source_file,
             const QString& image_error) {
  const QString controller = QString::fromStdString(controllerDisplayName(report.controller));
  // Every setting that differs from the controller's defaults, so that a reader can run it again.
  QStringList changed;
  for (const auto& [key, text] : settingsDifferingFromKind(report.controller)) {
    changed << QString::fromStdString(key + " = " + text).toHtmlEscaped();
  }
  const QString settings = changed.isEmpty() ? QString("the controller's defaults") : changed.join(", ");
  QString h;
  h += "<html><body style='font-family: sans-serif; font-size: 8pt'>";
  h += QString("<h2>Biopsy plan: %1</h2>").arg(esc(phantom.name));
  h += QString("<p>Phantom or session file: <b>%1</b><br>Date: %2 · NeedleLab %3 · controller: %4 (%5) · "
               "organ-at-risk margin %6 mm<br>Controller settings: %7 · sensor %8 · filter %9</p>")
           .arg(source_file.toHtmlEscaped(), QDateTime::currentDateTime().toString("yyyy-MM-dd HH:mm"),
                needlelabVersion(), controller.toHtmlEscaped(), QString::fromStdString(report.controller_name))
           .arg(report.margin_mm)
           .arg(settings, QString::fromStdString(report.controller.sensor).toHtmlEscaped(),
                QString::fromStdString(report.controller.filter).toHtmlEscaped());
  h += "<p style='background-color: #fff3cd'><b>Every figure in this report comes from a simulation</b> of the "
       "phantom's needle and tissue model (NeedleLab). None is a measurement, and none is a clinical "
       "prediction for a patient.</p>";
  if (!image_error.isEmpty()) {
    h += "<p><b>The slice image is not shown:</b> " + image_error.toHtmlEscaped() + "</p>";
  }
  h += "<p align=center><img src='slice.png' width='640'></p>";
  h += "<table border=1 cellspacing=0 cellpadding=3 width='100%'>";
  h += "<tr style='background-color: #eeeeee'><th rowspan=2>target</th><th "
       "rowspan=2>depth<br>[mm]</th>"
       "<th rowspan=2>lateral<br>y [mm]</th><th rowspan=2>template<br>hole</th><th "
       "rowspan=2>entry<br>[mm]</th>"
       "<th rowspan=2>straight<br>error<br>[mm]</th>"
       "<th rowspan=2>straight<br>deflection<br>[mm]</th><th "
       "rowspan=2>error<br>unsteered<br>[mm]</th>"
       "<th colspan=3>path following</th><th colspan=3>point stabilisation</th><th "
       "rowspan=2>warnings</th></tr>"
       "<tr style='background-color: #eeeeee'><th>P base / template [%]</th><th>min "
       "λ</th><th>steps</th>"
       "<th>P base / template [%]</th><th>min λ</th><th>steps</th></tr>";
  for (const PlanReportRow& r : report.rows) {
    QString warnings;
    for (const std::string& w : r.check.warnings) warnings += (warnings.isEmpty() ? "" : "<br>") + esc(w);
    const QString id = QString::number(r.target.id) + (r.target.name.empty() ? "" : " " + esc(r.target.name));
    h += QString(
             "<tr><td>%1</td><td align=right>%2</td><td align=right>%3</td><td>%4</td><td "
             "align=right>%5</td>"
             "<td align=right>%6</td><td align=right>%7</td><td align=right>%8</td>%9%10"
             "<td style='color: #b43c00'>%11</td></tr>")
             .arg(id, num(r.target.depth_mm, 2), num(r.target.y_mm, 2),
                  esc(templateHoleName(r.check.hole)), num(r.check.y_entry_mm, 2),
                  num(r.check.straight_error_mm, 2), num(r.deflection_mm, 2),
                  num(r.unsteered_error_mm, 3), runCells(r.path))
             .arg(runCells(r.point), warnings.isEmpty() ? "–" : warnings);
  }
  h += "</table>";
  h += "<p>P: the largest lateral travel of the needle base and of the template over the run, as a "
       "percentage of the target depth. min λ: the smallest tissue stretch along the needle (1: "
       "uncompressed; below the phantom's warning level the tissue is over-compressed). Template "
       "hole: rows by their offset from the template's reference row, with the entry's offset from "
       "the hole centre when the plan falls between holes. Straight error: how far the straight "
       "insertion from the entry passes from the target at its depth (0 for a free entry; through "
       "a hole, the part of the free entry's offset the hole cannot give, which steering must "
       "correct). Tip error without steering: the planned straight insertion in the model.</p>";
  h += QString("<p>Entry: <b>%1</b>.</p>")
           .arg(report.entry == EntryMode::kHole
                    ? "through the template hole nearest to the free entry"
                    : "free (the offset that makes the straight insertion hit)");
  h += "</body></html>";
  return h;
}

}  // namespace

bool planReportPdf(const PlanReport& report, const Phantom& phantom, const QString& source_file, QByteArray* pdf,
                   QString* error) {
  pdf->clear();
  QBuffer buffer(pdf);
  if (!buffer.open(QIODevice::WriteOnly)) {
    if (error) *error = "the PDF could not be made in memory";
    return false;
  }
  QPdfWriter writer(&buffer);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageOrientation(QPageLayout::Landscape);
  writer.setPageMargins(QMarginsF(12, 12, 12, 12), QPageLayout::Millimeter);
  writer.setResolution(150);
  writer.setTitle("Biopsy plan: " + QString::fromStdString(phantom.name));
  writer.setCreator(QString("NeedleLab ") + needlelabVersion());
  QTextDocument doc;
  QString image_error;
  doc.addResource(QTextDocument::ImageResource, QUrl("slice.png"), sliceImage(phantom, report, &image_error));
  doc.setHtml(html(report, phantom, source_file, image_error));
  doc.print(&writer);
  if (pdf->isEmpty()) {
    if (error) *error = "the PDF could not be made";
    return false;
  }
  return true;
}

}  // namespace needlelab::ui
