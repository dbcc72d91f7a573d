// The window's charts (ui/run_charts.h, ui/plot/qtcharts_plot.cpp): what they show before a
// run and with every series hidden.
#include <gtest/gtest.h>

#include <QApplication>
#include <QPushButton>
#include <QTest>

#include "control/settings.h"
#include "io/phantom_file.h"
#include "main_window.h"
#include "plot/plot.h"
#include "run_charts.h"
#include "session_controller.h"
#include "simulation_presenter.h"
#include "wait_for.h"

namespace needlelab::ui {
namespace {

const QString kPhantom = NEEDLELAB_PHANTOM_DIR "/prostate.json";

/// "(lo, hi)" for failure messages.
std::string rangeText(const QPointF& r) {
  return "(" + std::to_string(r.x()) + ", " + std::to_string(r.y()) + ")";
}

/// The range holds [lo, hi] and is at most `slack` times as wide (round ticks: ±5.7 mm is
/// drawn ±10 mm on the y axes' 4 intervals of 5).
::testing::AssertionResult spans(const QPointF& range, double lo, double hi, double slack = 1.6) {
  if (range.x() <= lo && range.y() >= hi && range.y() - range.x() <= slack * (hi - lo)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "range " << rangeText(range) << " should span [" << lo << ", " << hi
                                       << "] and be at most " << slack << "× as wide";
}

// Headless: no run, the default extent; a run without steps draws no point.
TEST(EmptyCharts, ShowTheExtentTheyWouldPlotNotZeroToOne) {
  RunCharts charts;
  ChartExtent e;
  e.depth_mm = 75.5;
  e.lateral_mm = 6.0;
  e.steps = 70;
  e.log10_cond = 6.0;
  charts.setExtent(e);
  ChartRun run;  // no steps, its start at the origin
  run.label = "target 1 · point · data";
  charts.show({run});
  EXPECT_EQ(charts.tip().pointCount("tip0"), 0);  // not a lone point at (0, 0)
  EXPECT_EQ(charts.inputs().pointCount("base0"), 0);
  EXPECT_TRUE(spans(charts.tip().xRange(), 0.0, 75.5));
  EXPECT_TRUE(spans(charts.tip().yRange(), -6.0, 6.0, 1.8));
  EXPECT_TRUE(spans(charts.inputs().xRange(), 0.0, 70.0));
  EXPECT_TRUE(spans(charts.inputs().yRange(), -6.0, 6.0, 1.8));
  EXPECT_TRUE(spans(charts.error().xRange(), 0.0, 75.5));
  EXPECT_TRUE(spans(charts.error().yRange(), -1.0, 1.0, 2.0));
  EXPECT_TRUE(spans(charts.conditioning().xRange(), 0.0, 70.0));
  EXPECT_TRUE(spans(charts.conditioning().yRange(), 0.0, 6.0));
  EXPECT_TRUE(spans(charts.limits().xRange(), 0.0, 70.0));
  for (const QString& name : RunCharts::chartNames()) {
    Plot* p = charts.chart(name);
    EXPECT_NE(p->xRange(), QPointF(0.0, 1.0)) << name.toStdString();
    EXPECT_NE(p->yRange(), QPointF(0.0, 1.0)) << name.toStdString();
    EXPECT_GT(p->yRange().y() - p->yRange().x(), 0.5) << name.toStdString() << " " << rangeText(p->yRange());
  }
}

// The extent of the paper's phantom: its tissue ends at 75.5 mm, its farthest target is
// 4.55 mm off the axis and 69.02 mm deep (70 steps of 1 mm).
TEST(EmptyCharts, TheExtentComesFromThePhantomAndTheController) {
  const Phantom phantom = loadPhantom(kPhantom.toStdString());
  ControllerSettings settings;
  const ChartExtent e = chartExtentOf(phantom, settings);
  EXPECT_DOUBLE_EQ(e.depth_mm, 75.5);
  EXPECT_NEAR(e.lateral_mm, 1.25 * 4.55, 1e-9);
  EXPECT_EQ(e.steps, 70);
  EXPECT_DOUBLE_EQ(e.log10_cond, 6.0);
}

// The window before any step: the inputs, error and cond(J) charts have no data and show
// the phantom's extent; the tip chart shows the plan and holds its depth. Every series
// hidden: the extent again, not 0…1.
TEST(EmptyCharts, TheWindowsChartsBeforeARunAndWithEverySeriesHidden) {
  MainWindow w;
  QString err;
  ASSERT_TRUE(w.sessions().loadPhantomFile(kPhantom, &err)) << err.toStdString();
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(waitFor([&] { return w.simulation().lastSnapshot().has_plan; }));
  w.simulation().renderFrame();
  RunCharts& charts = w.charts();
  EXPECT_EQ(charts.tip().pointCount("tip0"), 0);
  EXPECT_TRUE(spans(charts.inputs().xRange(), 0.0, 70.0));
  EXPECT_TRUE(spans(charts.inputs().yRange(), -5.6, 5.6, 1.8));
  EXPECT_TRUE(spans(charts.error().xRange(), 0.0, 75.5));
  EXPECT_TRUE(spans(charts.conditioning().yRange(), 0.0, 6.0));
  const double goal_depth = w.simulation().lastSnapshot().plan.goal[0];
  EXPECT_LE(charts.tip().xRange().x(), 0.0 + 1e-9);
  EXPECT_GE(charts.tip().xRange().y(), goal_depth);
  EXPECT_GT(charts.tip().yRange().y() - charts.tip().yRange().x(), 1.0) << rangeText(charts.tip().yRange());
  // Three steps, then every series of the inputs chart hidden.
  QTest::mouseClick(w.stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w.simulation().liveSteps().size() == 1; }));
  w.simulation().renderFrame();
  ASSERT_EQ(charts.inputs().pointCount("base0"), 2);
  charts.inputs().clickLegend("base0");
  charts.inputs().clickLegend("template0");
  EXPECT_FALSE(charts.inputs().seriesVisible("base0"));
  EXPECT_TRUE(spans(charts.inputs().xRange(), 0.0, 70.0));
  EXPECT_TRUE(spans(charts.inputs().yRange(), -5.6, 5.6, 1.8));
}

}  // namespace
}  // namespace needlelab::ui
