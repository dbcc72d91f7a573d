#pragma once

#include <QIcon>
#include <QString>
#include <QStringList>

namespace needlelab::ui {

// What the window shows about itself: its icon, the bundled examples, the Help menu's texts
// and the session's notes.

/// The application icon: the SVG and its PNG sizes from resources/.
[[nodiscard]] QIcon applicationIcon();
/// The bundled example sessions (":/examples/*.nlsession"), in order.
[[nodiscard]] QStringList exampleResources();
/// An example's title: the first line of its notes.
[[nodiscard]] QString exampleTitle(const QString& resource);
/// Help → Keyboard shortcuts (HTML).
[[nodiscard]] QString shortcutsText();
/// Help → About NeedleLab (HTML).
[[nodiscard]] QString aboutText();
/// The notes as the Notes dock shows them: the first line a title, paragraphs separated by
/// blank lines. Layout is bounded: at most 20,000 characters are shown, with a line saying
/// how many more the session holds, and long words are breakable.
[[nodiscard]] QString notesHtml(const QString& notes);

}  // namespace needlelab::ui
