#pragma once

#include <QByteArray>
#include <QString>
#include <utility>
#include <vector>

#include "phantom/phantom.h"
#include "study/plan_report.h"

namespace needlelab::ui {

/// Where the plan report's table lies on its pages (from 0).
struct PlanReportPages {
  int page_count = 0;
  /// Per target row, in the report's order: the page of its top and of its bottom.
  std::vector<std::pair<int, int>> rows;
  /// The pages on which the table's headings are drawn, one entry per drawing.
  std::vector<int> header_pages;
};

/// The plan report as a PDF a clinician can print (A4 landscape), into `pdf`: a header
/// naming the source file, the date, the version and the controller with every setting it
/// ran with, and saying that the figures come from a simulation; the slice with the targets;
/// one table row per target, never split across pages (a row that would cross a page's foot
/// starts the next page, under the table's headings again); "page i of n" at each page's
/// foot. The caller writes it (with its CSV, atomically). False with a message on failure.
/// `pages`, if given: where the rows fell. `keep_rows_whole` false: rows fall where the text
/// layout puts them (split or not), to show what the breaks prevent. Needs a QApplication.
bool planReportPdf(const PlanReport& report, const Phantom& phantom, const QString& source_file,
                   QByteArray* pdf, QString* error, PlanReportPages* pages = nullptr,
                   bool keep_rows_whole = true);

}  // namespace needlelab::ui
