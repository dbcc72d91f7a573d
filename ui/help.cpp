#include "help.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QtGlobal>

#include <Eigen/Core>

#include "io/session_file.h"
#include "version.h"

// The compiled-in resources (resources/needlelab.qrc) live in this static library: register
// them before the first window looks for its icons or examples. Outside any namespace, as
// Q_INIT_RESOURCE requires.
static void initNeedlelabResources() { Q_INIT_RESOURCE(needlelab); }

namespace needlelab::ui {

namespace {

/// The help texts' words, translated as the window speaks.
struct HelpText {
  Q_DECLARE_TR_FUNCTIONS(Help)
};

constexpr int kMaxShownNotesChars =
    20000;                                ///< Notes the dock lays out; the session keeps them all.
constexpr int kMaxShownTitleChars = 200;  ///< The notes' title (first line) the dock shows.
constexpr int kMaxUnbrokenChars = 60;     ///< A word this long gets a break opportunity.

/// Plain text for the notes dock, escaped, with a zero-width space (a break opportunity) after
/// every kMaxUnbrokenChars characters without a space: Qt lays an unbroken line out in time
/// quadratic in its length (a 0.25 MB token took 10 s), a broken one in linear time.
QString breakableHtml(const QString& text) {
  QString out;
  out.reserve(text.size() + text.size() / kMaxUnbrokenChars + 16);
  int run = 0;
  for (const QChar c : text) {
    run = c.isSpace() ? 0 : run + 1;
    if (run > kMaxUnbrokenChars) {
      out += QChar(0x200B);
      run = 1;
    }
    out += c;
  }
  return out.toHtmlEscaped();
}

}  // namespace

QString notesHtml(const QString& notes) {
  QString title = notes.section('\n', 0, 0);
  QString body = notes.section('\n', 1);
  qsizetype hidden = 0;
  if (title.size() > kMaxShownTitleChars) {
    body = title.mid(kMaxShownTitleChars) + '\n' + body;
    title = title.left(kMaxShownTitleChars) + QChar(0x2026);
  }
  if (body.size() > kMaxShownNotesChars) {
    hidden = body.size() - kMaxShownNotesChars;
    body.truncate(kMaxShownNotesChars);
  }
  QString html = "<h3>" + breakableHtml(title) + "</h3>";
  for (const QString& para : body.split("\n\n", Qt::SkipEmptyParts)) {
    html += "<p>" + breakableHtml(para.trimmed()).replace('\n', ' ') + "</p>";
  }
  if (hidden > 0) {
    html +=
        HelpText::tr("<p><i>%1 (%2 more characters are not shown here; the session keeps them)</i></p>")
            .arg(QChar(0x2026))
            .arg(hidden);
  }
  return html;
}

QIcon applicationIcon() {
  initNeedlelabResources();
  // The PNG sizes, drawn from resources/icons/needlelab.svg (an SVG engine would hide them).
  QIcon icon;
  for (int size : {16, 32, 48, 64, 128, 256}) {
    icon.addFile(QString(":/icons/needlelab-%1.png").arg(size), QSize(size, size));
  }
  return icon;
}

QStringList exampleResources() {
  initNeedlelabResources();
  QStringList out;
  for (const QString& f : QDir(":/examples").entryList({"*.nlsession"}, QDir::Files, QDir::Name)) {
    out << ":/examples/" + f;
  }
  return out;
}

QString exampleTitle(const QString& resource) {
  QFile f(resource);
  if (!f.open(QIODevice::ReadOnly)) return QFileInfo(resource).completeBaseName();
  try {
    const Session s = parseSession(f.readAll().toStdString(), resource.toStdString());
    const QString first = QString::fromStdString(s.notes).section('\n', 0, 0).trimmed();
    if (!first.isEmpty()) return first;
  } catch (const std::exception&) {
  }
  return QFileInfo(resource).completeBaseName();
}

QString shortcutsText() {
  return HelpText::tr("<table cellpadding='3'>"
         "<tr><td><b>F10</b></td><td>Step: one control step</td></tr>"
         "<tr><td><b>F5</b></td><td>Run / Pause (toggles)</td></tr>"
         "<tr><td><b>Shift+F5</b></td><td>Reset the run (it stays on the charts)</td></tr>"
         "<tr><td><b>Ctrl+0</b></td><td>Fit the whole scene in the slice view</td></tr>"
         "<tr><td><b>Ctrl+E</b></td><td>Exaggerate lateral distances on and off</td></tr>"
         "<tr><td><b>Ctrl++ / Ctrl+−</b></td><td>Zoom the slice view in and out, at the cursor (as the "
         "wheel does)</td></tr>"
         "<tr><td><b>Shift+drag</b></td><td>Measure a distance on the slice in mm (Escape or a click "
         "clears it); right-click the slice to hide its legends</td></tr>"
         "<tr><td><b>Delete</b></td><td>Delete the selected target (slice view)</td></tr>"
         "<tr><td><b>Ctrl+Z / Ctrl+Shift+Z</b></td><td>Undo / redo an edit</td></tr>"
         "<tr><td><b>Ctrl+O / Ctrl+S / Ctrl+Shift+S</b></td><td>Open, save, save session as</td></tr>"
         "<tr><td><b>Ctrl+Q</b></td><td>Quit (asks to save first)</td></tr>"
         "</table><p>Charts: drag a rectangle to zoom, right-click to see all the data, click a "
         "legend entry to hide or show its series.</p>");
}

QString aboutText() {
  return HelpText::tr("<h3>NeedleLab %1</h3>"
                 "<p>Simulation and steering of bevel-tip biopsy needles through a movable "
                 "template into layered tissue.</p>"
                 "<p>The model and controllers follow Y. Wang, L. Al-Zogbi, J. Liu, L. Shepard, "
                 "A. Ghazi, J. Tokuda, S. Leonard, A. Krieger and I. Iordachita, <i>Shape "
                 "Manipulation of Bevel-Tip Needles for Prostate Biopsy Procedures: A Comparison of "
                 "Two Resolved-Rate Controllers</i>.</p>"
                 "<p>Built with Qt %2 (running %3) and Eigen %4.%5.%6.</p>"
                 "<p>Licence: none chosen yet by the project (there is no LICENSE file); ask the "
                 "NeedleLab team before redistributing.</p>")
      .arg(needlelabVersion())
      .arg(QT_VERSION_STR)
      .arg(qVersion())
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
}

}  // namespace needlelab::ui
