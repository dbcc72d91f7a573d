#include "panels/panel_factories.h"

#include <QCoreApplication>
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
      {.id = "targets", .title = QT_TRANSLATE_NOOP("PanelFactory", "Targets"), .area = Qt::LeftDockWidgetArea, .min_width = 280,
       .make = [](Document& d) -> QWidget* { return new TargetsPanel(&d); }},
      // Targets and phantom share the left column as tabs: each gets its whole height.
      {.id = "phantom", .title = QT_TRANSLATE_NOOP("PanelFactory", "Phantom"), .area = Qt::LeftDockWidgetArea, .placement = B::kTabs,
       .beside = "targets", .make = [](Document& d) -> QWidget* { return new PhantomEditor(&d); }},
      // Never wider than it can show: the settings fit the dock, which scrolls only vertically.
      {.id = "controller", .title = QT_TRANSLATE_NOOP("PanelFactory", "Controller"), .area = Qt::RightDockWidgetArea, .scrolling = S::kVertical,
       .make = [](Document& d) -> QWidget* { return new ControllerPanel(&d); }},
      {.id = "charts", .title = QT_TRANSLATE_NOOP("PanelFactory", "Charts"), .area = Qt::BottomDockWidgetArea,
       .make = [](Document&) -> QWidget* { return new ChartsPanel; }},
      // The robustness form is tall: the dock scrolls rather than raise the window's minimum.
      {.id = "study", .title = QT_TRANSLATE_NOOP("PanelFactory", "Study"), .area = Qt::BottomDockWidgetArea, .scrolling = S::kBoth,
       .placement = B::kTabs, .beside = "charts",
       .make = [](Document& d) -> QWidget* {
         auto* tabs = new QTabWidget;
         tabs->addTab(new StudyPanel(&d), QCoreApplication::translate("PanelFactory", "Paper study"));
         tabs->addTab(new RobustnessPanel(&d), QCoreApplication::translate("PanelFactory", "Robustness (Monte Carlo)"));
         return tabs;
       }},
      // The session's notes (the bundled examples explain their lesson here), beside the slice.
      {.id = "notes", .title = QT_TRANSLATE_NOOP("PanelFactory", "Notes"), .area = Qt::RightDockWidgetArea, .placement = B::kAbove,
       .beside = "controller", .hidden = true, .tooltip = QT_TRANSLATE_NOOP("PanelFactory", "What this session is about"),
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
