// The window in German (issue 23, "Translatable, as Qt applications are"): the translator the
// application installs (ui/gui_main.h installTranslations) turns menus, docks and tabs German
// and makes the numbers it shows use the decimal comma; in English they are the source strings.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QTabWidget>
#include <QTableWidget>

#include "gui_main.h"
#include "main_window.h"
#include "panels/targets_panel.h"
#include "session_controller.h"
#include "slice_view.h"

namespace needlelab::ui {
namespace {

/// Restores the language the other tests expect (the source strings, C numbers) when a test ends.
class TranslationTest : public ::testing::Test {
 protected:
  void TearDown() override {
    qunsetenv("NEEDLELAB_LANG");
    installTranslations("C");
    QLocale::setDefault(saved_);
  }
  const QLocale saved_;
};

/// What the test reads off a window: titles and shown numbers.
struct Shown {
  QString file_menu, run_menu, targets_dock, charts_dock, tip_tab, mouse, depth_cell;
};

Shown showWindow() {
  MainWindow w;
  QString err;
  EXPECT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
  Shown s;
  const QList<QAction*> menus = w.menuBar()->actions();
  EXPECT_GE(menus.size(), 4);
  if (menus.size() >= 4) {
    s.file_menu = menus[0]->text();
    s.run_menu = menus[3]->text();
  }
  s.targets_dock = w.findChild<QDockWidget*>("targets")->windowTitle();
  s.charts_dock = w.findChild<QDockWidget*>("charts")->windowTitle();
  s.tip_tab = w.chartTabs()->tabText(0);
  emit w.sliceView()->mouseMovedMm(12.5, -3.25);
  s.mouse = w.findChild<QLabel*>("mouse_position")->text();
  const QTableWidget* targets = w.findChild<TargetsPanel*>()->table();
  EXPECT_GE(targets->rowCount(), 1);
  if (targets->rowCount() >= 1) s.depth_cell = targets->item(0, 2)->text();
  return s;
}

TEST_F(TranslationTest, GermanTurnsMenusDocksAndTabsGermanAndNumbersGetTheDecimalComma) {
  EXPECT_EQ(installTranslations("de"), "de_DE");
  const Shown de = showWindow();
  EXPECT_EQ(de.file_menu, "&Datei");
  EXPECT_EQ(de.run_menu, "&Lauf");
  EXPECT_EQ(de.targets_dock, "Ziele");
  EXPECT_EQ(de.charts_dock, "Diagramme");
  EXPECT_EQ(de.tip_tab, "Spitze");
  EXPECT_EQ(de.mouse, "x 12,50 mm, y -3,25 mm");
  EXPECT_EQ(de.depth_cell, "30,62");  // prostate.json's target 1 at depth 30.62 mm
}

TEST_F(TranslationTest, EnglishAndCShowTheSourceStringsAndTheDecimalPoint) {
  for (const QString lang : {"en", "C"}) {
    SCOPED_TRACE(lang.toStdString());
    installTranslations("de");  // and back: the German translator goes
    installTranslations(lang);
    const Shown en = showWindow();
    EXPECT_EQ(en.file_menu, "&File");
    EXPECT_EQ(en.run_menu, "&Run");
    EXPECT_EQ(en.targets_dock, "Targets");
    EXPECT_EQ(en.charts_dock, "Charts");
    EXPECT_EQ(en.tip_tab, "Tip");
    EXPECT_EQ(en.mouse, "x 12.50 mm, y -3.25 mm");
    EXPECT_EQ(en.depth_cell, "30.62");
  }
}

TEST_F(TranslationTest, TheEnvironmentPicksTheLanguageWhenNoneIsGiven) {
  qputenv("NEEDLELAB_LANG", "de");
  EXPECT_EQ(installTranslations(), "de_DE");
  EXPECT_EQ(showWindow().targets_dock, "Ziele");
  // Qt's own words too, where Debian ships them (qt6-translations-l10n).
  EXPECT_EQ(QCoreApplication::translate("QPlatformTheme", "Cancel"), "Abbrechen");
}

}  // namespace
}  // namespace needlelab::ui
