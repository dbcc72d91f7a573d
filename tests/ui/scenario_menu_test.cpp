// File → Open scenario (ui/scenario_menu.h): the bundled scenarios with their descriptions.
#include <gtest/gtest.h>

#include <QAction>
#include <QMenu>

#include "main_window.h"
#include "phantom/phantom.h"
#include "session_controller.h"
#include "scenario_menu.h"

namespace needlelab::ui {
namespace {

TEST(ScenarioMenu, ListsTheBundledScenariosWithTheirDescriptionsAndOpensOne) {
  EXPECT_EQ(scenarioDirectoryFor(NEEDLELAB_PHANTOM_DIR "/prostate.json"), NEEDLELAB_PHANTOM_DIR "/scenarios");
  EXPECT_EQ(scenarioDirectoryFor(NEEDLELAB_PHANTOM_DIR "/scenarios/grid.json"), NEEDLELAB_PHANTOM_DIR "/scenarios");
  EXPECT_TRUE(scenarioDirectoryFor("/tmp/nowhere/my.json").isEmpty());
  MainWindow w;
  QString err;
  ASSERT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
  QMenu* menu = w.findChild<QMenu*>("open_scenario");
  ASSERT_NE(menu, nullptr);
  emit menu->aboutToShow();
  QAction* drift = w.findChild<QAction*>("scenario:drift-lateral");
  ASSERT_NE(drift, nullptr);
  EXPECT_GE(menu->actions().size(), 6);
  EXPECT_TRUE(drift->toolTip().contains("drifts 3 mm laterally")) << drift->toolTip().toStdString();
  EXPECT_EQ(drift->statusTip(), drift->toolTip());
  EXPECT_TRUE(w.phantom().scene.motion.empty());
  drift->trigger();
  ASSERT_EQ(w.phantom().scene.motion.size(), 1u);
  EXPECT_EQ(w.phantom().scene.motion[0].layer, "prostate");
  // Opened from the scenarios folder, the menu still lists its siblings.
  emit menu->aboutToShow();
  EXPECT_NE(w.findChild<QAction*>("scenario:grid-worst"), nullptr);
}

}  // namespace
}  // namespace needlelab::ui
