#pragma once

class QPalette;

namespace needlelab::ui {

/// Whether `palette` is dark: its window darker than its text. (Qt 6.4, Debian 12's, has no
/// QStyleHints::colorScheme; a desktop that asks for a dark look gives such a palette.)
[[nodiscard]] bool isDarkPalette(const QPalette& palette);

/// Whether the window is dark: NEEDLELAB_THEME=dark or light if set, else the application
/// palette's own (isDarkPalette).
[[nodiscard]] bool darkTheme();

/// A dark palette (window 53/53/53, text near white, links and highlights blue) for
/// NEEDLELAB_THEME=dark on a light desktop.
[[nodiscard]] QPalette darkPalette();

/// Applies NEEDLELAB_THEME to the running application: "dark" on a light palette sets
/// darkPalette() with the Fusion style, "light" on a dark one the Fusion style's own light
/// palette; unset or anything else leaves the desktop's.
void applyThemeOverride();

}  // namespace needlelab::ui
