#pragma once

#include <QString>
#include <Qt>
#include <functional>
#include <vector>

class QWidget;

namespace needlelab::ui {

class Document;

/// One dockable panel of the window, as Qt Creator's plugins register navigation widgets:
/// the window makes a dock of each, in order, and never names a panel to place it. A new
/// panel is one row of panelFactories().
struct PanelFactory {
  /// How the dock holds the panel.
  enum class Scrolling {
    kNone,      ///< The panel as it is.
    kBoth,      ///< Scrolls rather than grows (a tall form).
    kVertical,  ///< Scrolls only vertically, never narrower than the panel.
  };
  /// How the dock joins the one named by `beside`.
  enum class Beside {
    kNone,   ///< On its own in `area`.
    kTabs,   ///< Tabbed with it (each gets the whole height); `beside` stays in front.
    kAbove,  ///< Above it, splitting its column.
  };
  QString id{};   ///< The dock's object name (saved window state, View ▸ Panels).
  const char* title = "";  ///< The dock's title, in English (translated when the dock is made).
  Qt::DockWidgetArea area = Qt::LeftDockWidgetArea;
  Scrolling scrolling = Scrolling::kNone;
  Beside placement = Beside::kNone;
  QString beside{};  ///< The id of an earlier panel (with kTabs or kAbove).
  int min_width = 0;      ///< Pixels (0: the panel's own).
  bool hidden = false;    ///< Shown when it has something to say (the notes).
  const char* tooltip = "";  ///< In English, as the title.
  std::function<QWidget*(Document&)> make{};
};

/// The window's panels, in the order they are made (and listed in View ▸ Panels): targets,
/// phantom, controller, charts, study, notes.
[[nodiscard]] const std::vector<PanelFactory>& panelFactories();

}  // namespace needlelab::ui
