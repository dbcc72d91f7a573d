#pragma once

#include <QObject>
#include <QString>
#include <vector>

#include "session/session.h"

class QUndoStack;

namespace needlelab::ui {

/// The open document behind the window: the phantom with its targets, the selected target,
/// the task and controller settings, and the kept runs, with one undo stack. Every edit goes
/// through an undoable command; runs are kept as they finish (not undoable, so that keeping
/// a run never cuts the redo history) and mark the document modified too. Panels observe the
/// signals and never hold their own copy of the data.
class Document : public QObject {
  Q_OBJECT

 public:
  /// For editPhantom: keep the current selection if the target still exists.
  static constexpr int kKeepSelection = -2;
  /// Kept runs beyond this are dropped, oldest first.
  static constexpr std::size_t kMaxKeptRuns = 50;

  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  [[nodiscard]] const Phantom& phantom() const { return session_.phantom; }
  [[nodiscard]] int selectedTarget() const { return session_.selected_target; }
  [[nodiscard]] Task task() const { return session_.task; }
  [[nodiscard]] const ControllerSettings& controller() const { return session_.controller; }
  [[nodiscard]] const std::vector<RunTrace>& keptRuns() const { return session_.runs; }
  /// Everything, as saved (without a run in progress, which the window adds).
  [[nodiscard]] const Session& session() const { return session_; }
  [[nodiscard]] QUndoStack* undoStack() const { return undo_; }

  /// The session file this document was opened from or saved to (empty for a phantom).
  [[nodiscard]] const QString& filePath() const { return file_path_; }
  /// Unsaved changes.
  [[nodiscard]] bool isModified() const;

  /// Replaces the whole document (a file was opened): clears the undo history, clean.
  void replace(Session session, const QString& file_path);
  /// The document was saved to `file_path`: clean from here.
  void markSaved(const QString& file_path);
  /// Unsaved changes that no edit made (work recovered after a crash).
  void markModified();

  // Edits. Each is one undoable command; a refused one changes nothing and says why, in
  // words (refusalInWords: "edit layer prostate refused: prostate: μ must be ≤ 1e7 Pa ...").
  /// What editPhantom would refuse a phantom for, as validation says it (the field's path in
  /// files and why: "layers[4].mu_pa: ..."); empty when it would take it.
  [[nodiscard]] static std::string phantomProblem(const Phantom& edited);
  /// The phantom (targets, layers, parameters), validated first; then selects
  /// `select_after` (a target id) or keeps the selection.
  bool editPhantom(const Phantom& edited, const QString& what, int select_after = kKeepSelection,
                   QString* error = nullptr);
  /// Task and controller settings, validated first.
  bool editController(Task task, const ControllerSettings& settings, const QString& what,
                      QString* error = nullptr);
  // Target edits (each one undoable). `said` tells the user what was done or why not.
  /// A new target at (x_mm, y_mm), selected; refused outside the tissue. Said: where it went,
  /// and whether it lies outside the biopsy organ.
  bool addTarget(double x_mm, double y_mm, QString* said = nullptr);
  /// Moves a target (its slope is dropped); refused outside the tissue.
  bool moveTarget(int id, double x_mm, double y_mm, QString* said = nullptr);
  /// The whole text becomes the target's name; false (nothing said) for no such target.
  bool renameTarget(int id, const QString& name, QString* said = nullptr);
  bool deleteTarget(int id, QString* said = nullptr);

  /// Adds a run to the kept runs (marks the document modified; not an undoable edit).
  void keepRun(RunTrace run);
  /// Removes every kept run (undoable).
  void clearKeptRuns();

  /// The last study's and campaign's tables as the window shows them: saved with the session,
  /// not undoable (as kept runs), and they mark the document modified.
  void setStudyResults(std::vector<StudyResultRow> rows);
  void setCampaignResults(std::vector<CampaignResultRow> rows);

  /// Selection is not an edit (not undoable, does not mark the document modified), but it is
  /// saved with it.
  void selectTarget(int id);

 signals:
  void phantomChanged();
  void selectionChanged(int id);
  void controllerChanged();
  void runsChanged();
  /// The study's or the campaign's table changed (a run finished, a session was opened).
  void resultsChanged();
  void modifiedChanged(bool modified);
  void filePathChanged(const QString& path);
  /// The document is now in another state than the last edit left it: an undo, a redo or a
  /// replaced document (emitted after the parts' own signals). What panels say about earlier
  /// edits (a refused value) is history from here.
  void historyMoved();

 private:
  friend class DocumentCommand;
  friend class ClearRunsCommand;
  /// The parts an edit replaces whole (undo and redo apply one of them).
  struct PhantomPart {
    Phantom phantom;
    int selected;
  };
  struct ControllerPart {
    Task task;
    ControllerSettings settings;
  };
  void applyPart(const PhantomPart& part);
  void applyPart(const ControllerPart& part);

  void setRunsDirty(bool dirty);

  Session session_;
  QString file_path_;
  QUndoStack* undo_ = nullptr;
  bool runs_dirty_ = false;  // runs kept since the last save
};

}  // namespace needlelab::ui
