// The plan report's PDF (ui/plan_report_pdf.h): its table rows never break across pages.
#include <gtest/gtest.h>

#include <set>

#include "control/settings.h"
#include "io/phantom_file.h"
#include "plan_report_pdf.h"
#include "study/plan_report.h"

namespace needlelab::ui {
namespace {

/// The bundled prostate phantom with `n` targets from 28 mm deep, 1 mm apart, each named:
/// enough rows for several pages.
Phantom manyTargets(int n) {
  Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  p.targets.clear();
  for (int i = 0; i < n; ++i) {
    Target t;
    t.id = i + 1;
    t.name = "T" + std::to_string(i + 1);
    t.depth_mm = 28.0 + i;
    t.y_mm = -1.0 - 0.09 * i;
    p.targets.push_back(t);
  }
  return p;
}

TEST(PlanReportPdf, EveryTargetRowLiesWholeOnOnePageUnderTheHeadings) {
  const Phantom phantom = manyTargets(40);
  const PlanReport report = makePlanReport(phantom, ControllerSettings{}, kDefaultOrganMarginMm, 2);
  ASSERT_EQ(report.rows.size(), 40u);
  // As the text layout alone puts them, some row crosses a page's foot (the check finds it).
  QByteArray pdf;
  QString err;
  PlanReportPages loose;
  ASSERT_TRUE(planReportPdf(report, phantom, "many.json", &pdf, &err, &loose, false)) << err.toStdString();
  ASSERT_EQ(loose.rows.size(), 40u);
  int split = 0;
  for (const auto& [top, bottom] : loose.rows) split += top != bottom;
  EXPECT_GT(split, 0) << "no row of the unbroken table crossed a page: the test shows nothing";
  // The report as written: every row on one page, the headings on every page with rows.
  PlanReportPages pages;
  ASSERT_TRUE(planReportPdf(report, phantom, "many.json", &pdf, &err, &pages)) << err.toStdString();
  EXPECT_TRUE(pdf.startsWith("%PDF-"));
  ASSERT_EQ(pages.rows.size(), 40u);
  EXPECT_GE(pages.page_count, 3);
  std::set<int> row_pages;
  for (std::size_t i = 0; i < pages.rows.size(); ++i) {
    EXPECT_EQ(pages.rows[i].first, pages.rows[i].second) << "target row " << i + 1 << " is split";
    row_pages.insert(pages.rows[i].first);
    if (i > 0) {
      EXPECT_GE(pages.rows[i].first, pages.rows[i - 1].second);  // in order
    }
  }
  const std::set<int> header_pages(pages.header_pages.begin(), pages.header_pages.end());
  EXPECT_EQ(header_pages, row_pages);
  EXPECT_EQ(pages.header_pages.size(), header_pages.size());  // once per page
}

}  // namespace
}  // namespace needlelab::ui
