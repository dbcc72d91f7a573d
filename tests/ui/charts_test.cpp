// The window's charts (ui/run_charts.h, ui/plot/qtcharts_plot.cpp): what they show before a
// run and with every series hidden.
#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QPalette>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>

#include "control/settings.h"
#include "io/phantom_file.h"
#include "main_window.h"
#include "plot/plot.h"
#include "run_charts.h"
#include "session_controller.h"
#include "simulation_presenter.h"
#include "theme.h"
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


// A dark palette: the charts dark with light labels, in the window; their files light
// (paper figures) whatever the window's theme, and the window's chart dark again after.
TEST(DarkTheme, ChartsFollowADarkPaletteAndTheirFiguresStayLight) {
  const QPalette old = QApplication::palette();
  {
    RunCharts light;
    EXPECT_GT(light.tip().backgroundColor().lightness(), 200);
    EXPECT_LT(light.tip().axisLabelColor().lightness(), 100);
  }
  QApplication::setPalette(darkPalette());
  ASSERT_TRUE(isDarkPalette(QApplication::palette()));
  {
    RunCharts charts;
    ChartExtent e;
    charts.setExtent(e);
    charts.show({});
    for (const QString& name : RunCharts::chartNames()) {
      EXPECT_LT(charts.chart(name)->backgroundColor().lightness(), 90) << name.toStdString();
      EXPECT_GT(charts.chart(name)->axisLabelColor().lightness(), 170) << name.toStdString();
    }
    // A black series (the Limits chart's "insertion clipped" marks) is drawn in the text
    // colour on the dark chart, where black would vanish.
    charts.tip().setSeries("black", "black marks", {{1.0, 1.0}}, QColor(0, 0, 0), SeriesStyle::kMarkers);
    EXPECT_GT(charts.tip().seriesColor("black").lightness(), 170);
    QTemporaryDir dir;
    const QString file = dir.filePath("tip.png");
    QString err;
    FigureOptions options;
    options.size = QSizeF(600, 400);
    ASSERT_TRUE(charts.tip().exportFigure(file, options, &err)) << err.toStdString();
    const QImage image(file);
    ASSERT_FALSE(image.isNull());
    // The corners, and most of the figure, are white; the labels are dark.
    for (const QPoint& p : {QPoint(1, 1), QPoint(image.width() - 2, 1), QPoint(1, image.height() - 2)}) {
      EXPECT_GT(image.pixelColor(p).lightness(), 240) << p.x() << "," << p.y();
    }
    int light_pixels = 0, dark_pixels = 0;
    for (int y = 0; y < image.height(); y += 2) {
      for (int x = 0; x < image.width(); x += 2) {
        const int l = image.pixelColor(x, y).lightness();
        light_pixels += l > 230;
        dark_pixels += l < 80;
      }
    }
    EXPECT_GT(light_pixels, 0.8 * (image.width() / 2) * (image.height() / 2));
    EXPECT_GT(dark_pixels, 50);  // the axes' numbers and titles
    // The older export too, and the window's chart is dark again after both.
    ASSERT_TRUE(charts.tip().exportTo(dir.filePath("tip2.png"), QSize(600, 400), &err)) << err.toStdString();
    EXPECT_GT(QImage(dir.filePath("tip2.png")).pixelColor(1, 1).lightness(), 240);
    EXPECT_LT(charts.tip().backgroundColor().lightness(), 90);
    // Back to a light palette: the window's chart follows.
    EXPECT_GT(charts.tip().seriesColor("black").lightness(), 170);  // after the exports too
    QApplication::setPalette(old);
    QApplication::processEvents();
    EXPECT_GT(charts.tip().backgroundColor().lightness(), 200);
    EXPECT_EQ(charts.tip().seriesColor("black"), QColor(0, 0, 0));  // black again on white
  }
  QApplication::setPalette(old);
}

}  // namespace
}  // namespace needlelab::ui
