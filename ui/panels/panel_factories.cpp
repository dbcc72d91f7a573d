#include "panels/panel_factories.h"

#include <QTabWidget>
#include <QTextBrowser>

#include "panels/charts_panel.h"
#include "panels/controller_panel.h"
#include "panels/phantom_editor.h"
#include "panels/robustness_panel.h"
#include "panels/study_panel.h"
#include "panels/targets_panel.h"

namespace needlelab::ui {

const std::vector<PanelFactory>& panelFactories() {
  using S = PanelFactory::Scrolling;
  using B = PanelFactory::Beside;
  static const std::vector<PanelFactory> factories = {
      {.id = "targets", .title = "Targets", .area = Qt::LeftDockWidgetArea, .min_width = 280,
       .make = [](Document& d) -> QWidget* { return new TargetsPanel(&d); }},
      // Targets and phantom share the left column as tabs: each gets its whole height.
      {.id = "phantom", .title = "Phantom", .area = Qt::LeftDockWidgetArea, .placement = B::kTabs,
       .beside = "targets", .make = [](Document& d) -> QWidget* { return new PhantomEditor(&d); }},
      // Never wider than it can show: the settings fit the dock, which scrolls only vertically.
      {.id = "controller", .title = "Controller", .area = Qt::RightDockWidgetArea, .scrolling = S::kVertical,
       .make = [](Document& d) -> QWidget* { return new ControllerPanel(&d); }},
      {.id = "charts", .title = "Charts", .area = Qt::BottomDockWidgetArea,
       .make = [](Document&) -> QWidget* { return new ChartsPanel; }},
      // The robustness form is tall: the dock scrolls rather than raise the window's minimum.
      {.id = "study", .title = "Study", .area = Qt::BottomDockWidgetArea, .scrolling = S::kBoth,
       .placement = B::kTabs, .beside = "charts",
       .make = [](Document& d) -> QWidget* {
         auto* tabs = new QTabWidget;
         tabs->addTab(new StudyPanel(&d), "Paper study");
         tabs->addTab(new RobustnessPanel(&d), "Robustness (Monte Carlo)");
         return tabs;
       }},
      // The session's notes (the bundled examples explain their lesson here), beside the slice.
      {.id = "notes", .title = "Notes", .area = Qt::RightDockWidgetArea, .placement = B::kAbove,
       .beside = "controller", .hidden = true, .tooltip = "What this session is about",
       .make = [](Document&) -> QWidget* {
         auto* notes = new QTextBrowser;
         notes->setObjectName("notes_view");
         notes->setOpenExternalLinks(true);
         notes->setMinimumWidth(220);
         return notes;
       }},
  };
  return factories;
}

}  // namespace needlelab::ui
