#pragma once

#include <QObject>
#include <QString>
#include <memory>

#include "session/session.h"

class QLockFile;
class QMenu;
class QTimer;
class QWidget;

namespace needlelab::ui {

class Dialogs;
class Document;
class SimulationPresenter;

/// The document's files: opening a phantom, a session or a bundled example, saving (asking
/// first where unsaved changes would be replaced), the recent files, and autosave with
/// recovery after a crash. Each returns false with a message naming the file; the current
/// work is kept.
class SessionController : public QObject {
  Q_OBJECT

 public:
  /// `window` parents the dialogs; `dialogs` is the window's (tests replace it).
  SessionController(Document& doc, SimulationPresenter& sim, QWidget* window,
                    const std::unique_ptr<Dialogs>& dialogs);
  /// Destroyed without a crash (a screenshot, a test): nothing to recover.
  ~SessionController() override;

  // Files. (The menu actions ask to save unsaved changes first; these do not.)
  bool loadPhantomFile(const QString& file, QString* error);
  bool openSession(const QString& file, QString* error);
  /// Opens a bundled example (not as a file of the user's: Save asks where).
  bool openExample(const QString& resource, QString* error);
  bool saveSessionTo(const QString& file, QString* error);
  /// A new session, not yet saved anywhere: the bundled prostate phantom (compiled in as
  /// ":/phantoms/prostate.json") with the default task and controller, no runs.
  bool newSession(QString* error);
  /// The document as saved, with the run in progress.
  [[nodiscard]] Session session() const;
  /// Unsaved changes: edits, kept runs or steps of the live run since the last save.
  [[nodiscard]] bool hasUnsavedChanges() const;
  /// What the window's title names: the file, the example or the phantom.
  [[nodiscard]] QString documentName() const;

  // The menu actions: through the dialogs, asking to save unsaved changes first.
  void newSessionInteractive();
  void openPhantomInteractive();
  void openSessionInteractive();
  void openExampleInteractive(const QString& resource);
  void save();
  /// "Save as" through the dialogs; false if cancelled or failed.
  bool saveAs();
  /// Asks to save unsaved changes before they would be replaced; false if the user cancels.
  bool maybeSave(const QString& why);
  /// The menu this fills with the recent files (setting recentFiles), now and on each change.
  void setRecentMenu(QMenu* menu);

  // Autosave and recovery. Unsaved work is written every autosaveIntervalS() seconds
  // (setting "autosave/interval_s", default 60, 0 for never) to recoveryFile(); a normal
  // quit or a save removes it. A recovery file of a process that is gone (a crash, a kill)
  // is offered at the next start.
  [[nodiscard]] static QString recoveryDirectory();
  [[nodiscard]] static QString recoveryFileOf(qint64 pid);
  [[nodiscard]] QString recoveryFile() const;
  [[nodiscard]] static int autosaveIntervalS();
  /// Writes the unsaved work now (removes the recovery file when there is none).
  void autosaveNow();
  /// Offers the work of a window that did not close normally; true if it was recovered.
  bool offerRecovery();
  /// The work was saved or deliberately discarded: the recovery file goes.
  void removeRecoveryFile();

 signals:
  void message(const QString& text);
  /// A new document was opened (the window shows its notes and fits the view).
  void opened();
  /// A phantom file was opened (File → Open scenario lists the scenarios beside it).
  void phantomOpened(const QString& file);
  /// The title's name or the unsaved state may have changed.
  void titleChanged();

 private:
  void addRecentFile(const QString& file);
  void rebuildRecentMenu();
  /// Replaces the document with `s` (the live run goes with the old one).
  void replaceDocument(Session s, const QString& file_path);

  Document& doc_;
  SimulationPresenter& sim_;
  QWidget* window_;
  const std::unique_ptr<Dialogs>& dialogs_;
  QString example_title_;
  QMenu* recent_menu_ = nullptr;
  QTimer* autosave_timer_ = nullptr;
  std::unique_ptr<QLockFile> recovery_lock_;
};

}  // namespace needlelab::ui
