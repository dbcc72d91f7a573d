#include "plan_report_pdf.h"

#include <QLocale>
#include <QDateTime>
#include <QImage>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QBuffer>
#include <QAbstractTextDocumentLayout>
#include <QCoreApplication>
#include <QFontMetricsF>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextFrame>
#include <QTextTable>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <QTextDocument>
#include <QUrl>

#include "core_words.h"
#include "control/registry.h"
#include "slice_view.h"
#include "version.h"

namespace needlelab::ui {

namespace {

/// A number in the report's language (the window's; the command line renders in the C locale).
QString num(double v, int decimals) { return QLocale().toString(v, 'f', decimals); }

QString esc(const std::string& s) { return QString::fromStdString(s).toHtmlEscaped(); }

/// The slice with every target (labels, template, organs), as the window draws it.
QImage sliceImage(const Phantom& phantom, const PlanReport& report, QString* image_error) {
  SliceView view;
  view.setPhantom(phantom);
  *image_error = view.backgroundError();
  QMap<int, TargetInfo> info;
  for (const PlanReportRow& r : report.rows) {
    QStringList warnings;
    for (const TargetWarning& w : r.check.warnings) warnings << QString::fromStdString(warningText(w, windowWords()));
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

/// The report's words, translated as the window speaks.
struct PlanReportText {
  Q_DECLARE_TR_FUNCTIONS(PlanReport)
};

QString runCells(const RunResult& r) {
  if (r.steps == 0 && r.stop == StopReason::kRunning) return "<td>–</td><td>–</td><td>–</td>";
  const QString failed = r.success() ? QString() : QString("<br><i>%1</i>").arg(coreWord(stopReasonText(r.stop)));
  return QString("<td align=right>%1 / %2%3</td><td align=right>%4</td><td align=right>%5</td>")
      .arg(num(r.effort.p_base, 2), num(r.effort.p_template, 2), failed, num(r.min_stretch, 3))
      .arg(r.steps);
}

/// The report's HTML in pieces: what comes before the table, the table's two heading rows,
/// a row per target, and what comes after.
struct ReportHtml {
  QString head, headings, tail;
  QStringList rows;
};

ReportHtml reportHtml(const PlanReport& report, const Phantom& phantom, const QString& source_file,
                      const QString& image_error) {
  ReportHtml out;
  const QString controller = QString::fromStdString(controllerDisplayName(report.controller, windowWords()));
  // Every setting that differs from the controller's defaults, so that a reader can run it again.
  QStringList changed;
  for (const auto& [key, text] : settingsDifferingFromKind(report.controller)) {
    changed << QString::fromStdString(key + " = " + text).toHtmlEscaped();
  }
  const QString settings = changed.isEmpty() ? PlanReportText::tr("the controller's defaults") : changed.join(", ");
  QString& h = out.head;
  h += "<html><body style='font-family: sans-serif; font-size: 8pt'>";
  h += "<h2>" + PlanReportText::tr("Biopsy plan: %1").arg(esc(phantom.name)) + "</h2>";
  h += "<p>" +
       PlanReportText::tr("Phantom or session file: <b>%1</b><br>Date: %2 · NeedleLab %3 · controller: %4 (%5) · "
          "organ-at-risk margin %6 mm<br>Controller settings: %7 · sensor %8 · filter %9")
           .arg(source_file.toHtmlEscaped(), QDateTime::currentDateTime().toString("yyyy-MM-dd HH:mm"),
                needlelabVersion(), controller.toHtmlEscaped(), QString::fromStdString(report.controller_name))
           .arg(report.margin_mm)
           .arg(settings, QString::fromStdString(report.controller.sensor).toHtmlEscaped(),
                QString::fromStdString(report.controller.filter).toHtmlEscaped()) +
       "</p>";
  h += "<p style='background-color: #fff3cd'>" +
       PlanReportText::tr("<b>Every figure in this report comes from a simulation</b> of the phantom's needle and tissue "
          "model (NeedleLab). None is a measurement, and none is a clinical prediction for a patient.") +
       "</p>";
  if (!image_error.isEmpty()) {
    h += "<p><b>" + PlanReportText::tr("The slice image is not shown:") + "</b> " + image_error.toHtmlEscaped() + "</p>";
  }
  h += "<p align=center><img src='slice.png' width='640'></p>";
  const QString two = "<th rowspan=2>%1</th>";
  out.headings = "<tr style='background-color: #eeeeee'>" + two.arg(PlanReportText::tr("target")) +
                 two.arg(PlanReportText::tr("depth<br>[mm]")) + two.arg(PlanReportText::tr("lateral<br>y [mm]")) +
                 two.arg(PlanReportText::tr("template<br>hole")) + two.arg(PlanReportText::tr("entry<br>[mm]")) +
                 two.arg(PlanReportText::tr("straight<br>error<br>[mm]")) + two.arg(PlanReportText::tr("straight<br>deflection<br>[mm]")) +
                 two.arg(PlanReportText::tr("error<br>unsteered<br>[mm]")) + "<th colspan=3>" + PlanReportText::tr("path following") +
                 "</th><th colspan=3>" + PlanReportText::tr("point stabilisation") + "</th>" + two.arg(PlanReportText::tr("warnings")) +
                 "</tr><tr style='background-color: #eeeeee'>";
  for (int task = 0; task < 2; ++task) {
    out.headings += "<th>" + PlanReportText::tr("P base / template [%]") + "</th><th>" + PlanReportText::tr("min λ") + "</th><th>" +
                    PlanReportText::tr("steps") + "</th>";
  }
  out.headings += "</tr>";
  for (const PlanReportRow& r : report.rows) {
    QString warnings;
    for (const TargetWarning& w : r.check.warnings) warnings += (warnings.isEmpty() ? "" : "<br>") + esc(warningText(w, windowWords()));
    const QString id = QString::number(r.target.id) + (r.target.name.empty() ? "" : " " + esc(r.target.name));
    out.rows << QString(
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
  QString& t = out.tail;
  t += "<p>" +
       PlanReportText::tr("P: the largest lateral travel of the needle base and of the template over the run, as a "
          "percentage of the target depth. min λ: the smallest tissue stretch along the needle (1: "
          "uncompressed; below the phantom's warning level the tissue is over-compressed). Template "
          "hole: rows by their offset from the template's reference row, with the entry's offset from "
          "the hole centre when the plan falls between holes. Straight error: how far the straight "
          "insertion from the entry passes from the target at its depth (0 for a free entry; through "
          "a hole, the part of the free entry's offset the hole cannot give, which steering must "
          "correct). Tip error without steering: the planned straight insertion in the model.") +
       "</p>";
  t += "<p>" +
       PlanReportText::tr("Entry: <b>%1</b>.")
           .arg(report.entry == EntryMode::kHole ? PlanReportText::tr("through the template hole nearest to the free entry")
                                                 : PlanReportText::tr("free (the offset that makes the straight insertion hit)")) +
       "</p>";
  t += "</body></html>";
  return out;
}

/// The whole document: the table split into one table per page, each after a page break and
/// with the headings again, before the rows in `breaks` (indices into html.rows).
/// `tail_break`: the notes after the table start a new page.
QString documentHtml(const ReportHtml& html, const std::set<int>& breaks, bool tail_break) {
  const QString table = "<table border=1 cellspacing=0 cellpadding=3 width='100%'%1>";
  QString h = html.head + table.arg("") + html.headings;
  for (int i = 0; i < html.rows.size(); ++i) {
    if (breaks.count(i)) h += "</table>" + table.arg(" style='page-break-before: always'") + html.headings;
    h += html.rows[i];
  }
  h += "</table>";
  if (tail_break) h += "<div style='page-break-before: always'></div>";
  return h + html.tail;
}

/// Whether a block after the last table (the notes) crosses a page's foot.
bool tailSplit(QTextDocument& doc, double page_height) {
  const std::vector<QTextTable*> tables = [&] {
    std::vector<QTextTable*> out;
    for (QTextFrame* f : doc.rootFrame()->childFrames()) {
      if (auto* t = qobject_cast<QTextTable*>(f)) out.push_back(t);
    }
    return out;
  }();
  const int after = tables.empty() ? 0 : tables.back()->lastPosition();
  for (QTextBlock b = doc.findBlock(after); b.isValid(); b = b.next()) {
    if (b.position() <= after) continue;
    const QRectF r = doc.documentLayout()->blockBoundingRect(b);
    if (r.height() > 0 && std::floor(r.top() / page_height) != std::floor((r.bottom() - 1e-6) / page_height)) {
      return true;
    }
  }
  return false;
}

/// The tables of the document, in order.
std::vector<QTextTable*> tablesOf(QTextDocument& doc) {
  std::vector<QTextTable*> out;
  for (QTextFrame* f : doc.rootFrame()->childFrames()) {
    if (auto* t = qobject_cast<QTextTable*>(f)) out.push_back(t);
  }
  return out;
}

/// Top and bottom (document coordinates) of row `row` of `table`: its cells' blocks.
std::pair<double, double> rowSpan(QTextDocument& doc, QTextTable* table, int row) {
  double top = std::numeric_limits<double>::infinity(), bottom = -top;
  QAbstractTextDocumentLayout* layout = doc.documentLayout();
  for (int c = 0; c < table->columns(); ++c) {
    const QTextTableCell cell = table->cellAt(row, c);
    if (!cell.isValid() || cell.row() != row) continue;  // spanned from the row above
    for (QTextBlock b = cell.firstCursorPosition().block();; b = b.next()) {
      const QRectF r = layout->blockBoundingRect(b);
      top = std::min(top, r.top());
      bottom = std::max(bottom, r.bottom());
      if (b == cell.lastCursorPosition().block() || !b.isValid()) break;
    }
  }
  return {top, bottom};
}

/// The page (from 0) that document coordinate y lies on, pages `page_height` high.
int pageAt(double y, double page_height) { return static_cast<int>(std::floor(y / page_height)); }

/// Where the target rows lie: per row its top and bottom page; the pages holding headings.
PlanReportPages pagesOf(QTextDocument& doc, double page_height) {
  PlanReportPages out;
  out.page_count = doc.pageCount();
  for (QTextTable* t : tablesOf(doc)) {
    out.header_pages.push_back(pageAt(rowSpan(doc, t, 0).first, page_height));
    for (int r = 2; r < t->rows(); ++r) {
      const auto [top, bottom] = rowSpan(doc, t, r);
      out.rows.push_back({pageAt(top, page_height), pageAt(bottom - 1e-6, page_height)});
    }
  }
  return out;
}

}  // namespace

bool planReportPdf(const PlanReport& report, const Phantom& phantom, const QString& source_file, QByteArray* pdf,
                   QString* error, PlanReportPages* pages, bool keep_rows_whole) {
  pdf->clear();
  QBuffer buffer(pdf);
  if (!buffer.open(QIODevice::WriteOnly)) {
    if (error) *error = PlanReportText::tr("the PDF could not be made in memory");
    return false;
  }
  QPdfWriter writer(&buffer);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageOrientation(QPageLayout::Landscape);
  writer.setPageMargins(QMarginsF(12, 12, 12, 12), QPageLayout::Millimeter);
  writer.setResolution(150);
  writer.setTitle(PlanReportText::tr("Biopsy plan: %1").arg(QString::fromStdString(phantom.name)));
  writer.setCreator(QString("NeedleLab ") + needlelabVersion());
  QTextDocument doc;
  doc.documentLayout()->setPaintDevice(&writer);
  QString image_error;
  doc.addResource(QTextDocument::ImageResource, QUrl("slice.png"), sliceImage(phantom, report, &image_error));
  const ReportHtml html = reportHtml(report, phantom, source_file, image_error);
  // Pages as the writer's, less a line at the foot for the page number.
  const QFont footer_font("sans-serif", 7);
  const double footer = 2.0 * QFontMetricsF(footer_font, &writer).height();
  const QSizeF page(writer.width(), writer.height() - footer);
  bool tail_break = false;
  auto layOut = [&](const std::set<int>& breaks) {
    doc.setHtml(documentHtml(html, breaks, tail_break));
    QTextFrameFormat root = doc.rootFrame()->frameFormat();
    root.setMargin(0);  // the writer's margins are the page's
    doc.rootFrame()->setFrameFormat(root);
    doc.setPageSize(page);
  };
  // Each target's row whole on one page: a row that crosses a page's foot starts a new page,
  // with the table's headings again. Each break moves only the rows after it, so one pass
  // down the rows finds them (a layout per page).
  std::set<int> breaks;
  layOut(breaks);
  for (std::size_t row = 0; keep_rows_whole;) {
    const PlanReportPages now = pagesOf(doc, page.height());
    while (row < now.rows.size() && now.rows[row].first == now.rows[row].second) ++row;
    if (row == now.rows.size()) break;
    if (breaks.count(static_cast<int>(row))) {  // taller than a page: left as it falls, the rest kept whole
      ++row;
      continue;
    }
    breaks.insert(static_cast<int>(row));
    layOut(breaks);
  }
  // The notes after the table whole too (a line of them was cut at the foot).
  if (keep_rows_whole && tailSplit(doc, page.height())) {
    tail_break = true;
    layOut(breaks);
  }
  if (pages) *pages = pagesOf(doc, page.height());
  // The pages, each with its number at the foot.
  QPainter painter(&writer);
  const int count = doc.pageCount();
  for (int i = 0; i < count; ++i) {
    if (i > 0) writer.newPage();
    painter.save();
    painter.translate(0, -i * page.height());
    doc.drawContents(&painter, QRectF(QPointF(0, i * page.height()), page));
    painter.restore();
    painter.setFont(footer_font);
    painter.setPen(Qt::black);
    painter.drawText(QRectF(0, page.height(), page.width(), footer), Qt::AlignRight | Qt::AlignBottom,
                     PlanReportText::tr("page %1 of %2").arg(i + 1).arg(count));
  }
  painter.end();
  if (pdf->isEmpty()) {
    if (error) *error = PlanReportText::tr("the PDF could not be made");
    return false;
  }
  return true;
}

}  // namespace needlelab::ui
