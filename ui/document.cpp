#include "document.h"

#include <QLocale>

#include <QUndoCommand>
#include <QUndoStack>
#include <algorithm>
#include <functional>
#include <optional>

#include "control/registry.h"
#include "field_words.h"
#include "phantom/plan_safety.h"

namespace needlelab::ui {

/// One undoable edit of one part of the document, both versions kept whole.
class DocumentCommand : public QUndoCommand {
 public:
  template <class Part>
  DocumentCommand(Document* doc, Part before, Part after, const QString& text)
      : QUndoCommand(text) {
    apply_before_ = [doc, p = std::move(before)] { doc->applyPart(p); };
    apply_after_ = [doc, p = std::move(after)] { doc->applyPart(p); };
    doc_ = doc;
  }
  void undo() override {
    apply_before_();
    emit doc_->historyMoved();
  }
  void redo() override {
    apply_after_();
    if (pushed_) emit doc_->historyMoved();  // the first redo is the edit itself (push)
    pushed_ = true;
  }

 private:
  Document* doc_ = nullptr;
  std::function<void()> apply_before_, apply_after_;
  bool pushed_ = false;
};

/// Removes every kept run; undo restores them.
class ClearRunsCommand : public QUndoCommand {
 public:
  explicit ClearRunsCommand(Document* doc) : QUndoCommand(Document::tr("clear kept runs")), doc_(doc) {}
  void redo() override {
    removed_ = std::move(doc_->session_.runs);
    doc_->session_.runs.clear();
    emit doc_->runsChanged();
  }
  void undo() override {
    // Runs kept since the clear stay, after the restored ones.
    std::vector<RunTrace>& runs = doc_->session_.runs;
    runs.insert(runs.begin(), std::make_move_iterator(removed_.begin()),
                std::make_move_iterator(removed_.end()));
    removed_.clear();
    emit doc_->runsChanged();
  }

 private:
  Document* doc_;
  std::vector<RunTrace> removed_;
};

Document::Document(QObject* parent) : QObject(parent), undo_(new QUndoStack(this)) {
  connect(undo_, &QUndoStack::cleanChanged, this, [this](bool clean) {
    emit modifiedChanged(!clean || runs_dirty_);
  });
}

Document::~Document() = default;

bool Document::isModified() const { return !undo_->isClean() || runs_dirty_; }

void Document::setRunsDirty(bool dirty) {
  const bool before = isModified();
  runs_dirty_ = dirty;
  if (isModified() != before) emit modifiedChanged(isModified());
}

void Document::replace(Session session, const QString& file_path) {
  undo_->clear();
  session_ = std::move(session);
  if (!session_.phantom.findTarget(session_.selected_target)) session_.selected_target = -1;
  file_path_ = file_path;
  runs_dirty_ = false;
  emit filePathChanged(file_path_);
  emit phantomChanged();
  emit selectionChanged(session_.selected_target);
  emit controllerChanged();
  emit runsChanged();
  emit resultsChanged();
  emit modifiedChanged(false);
  emit historyMoved();
}

void Document::markModified() { setRunsDirty(true); }

void Document::markSaved(const QString& file_path) {
  file_path_ = file_path;
  runs_dirty_ = false;
  undo_->setClean();
  emit filePathChanged(file_path_);
  emit modifiedChanged(false);
}

std::string Document::phantomProblem(const Phantom& edited) {
  std::string err = validateScene(edited.scene);
  if (err.empty()) err = validateTargets(edited.scene, edited.targets);
  if (err.empty() && edited.background) err = validateBackground(*edited.background);
  return err;
}

bool Document::editPhantom(const Phantom& edited, const QString& what, int select_after,
                           QString* error) {
  if (const std::string err = phantomProblem(edited); !err.empty()) {
    if (error) *error = tr("%1 refused: %2").arg(what, refusalInWords(err, &edited));
    return false;
  }
  int sel = select_after == kKeepSelection ? session_.selected_target : select_after;
  if (!edited.findTarget(sel)) sel = edited.targets.empty() ? -1 : edited.targets.back().id;
  undo_->push(new DocumentCommand(this, Document::PhantomPart{session_.phantom, session_.selected_target},
                                  Document::PhantomPart{edited, sel}, what));
  return true;
}

bool Document::editController(Task task, const ControllerSettings& settings, const QString& what,
                              QString* error) {
  if (const std::string err = validateControllerSettings(settings); !err.empty()) {
    if (error) *error = tr("%1 refused: %2").arg(what, refusalInWords(err));
    return false;
  }
  if (task == session_.task && settings == session_.controller) return true;  // nothing to do
  undo_->push(new DocumentCommand(this, Document::ControllerPart{session_.task, session_.controller},
                                  Document::ControllerPart{task, settings}, what));
  return true;
}

bool Document::addTarget(double x_mm, double y_mm, QString* said) {
  const auto say = [said](const QString& text) {
    if (said) *said = text;
  };
  if (session_.phantom.scene.tissue.layerAt(x_mm) < 0 || x_mm <= 0.0) {
    say(tr("no target added: x = %1 mm is outside the tissue (refused)").arg(QLocale().toString(x_mm, 'f', 1)));
    return false;
  }
  Phantom p = session_.phantom;
  int id = 1;
  for (const Target& t : p.targets) id = std::max(id, t.id + 1);
  Target t;
  t.id = id;
  t.depth_mm = x_mm;
  t.y_mm = y_mm;
  p.targets.push_back(t);
  // Whether it lies in the organ the targets should lie in (checked before the edit).
  QString where;
  if (const Organ* organ = biopsyOrgan(session_.phantom); organ && !insidePolygon(organ->outline_mm, x_mm, y_mm)) {
    where = tr(" — outside the %1").arg(QString::fromStdString(organ->name));
  }
  QString err;
  if (!editPhantom(p, tr("add target %1").arg(id), id, &err)) {
    say(err);
    return false;
  }
  const QLocale shown;
  say(tr("added target %1 at depth %2 mm, y %3 mm%4")
          .arg(QString::number(id), shown.toString(x_mm, 'f', 1), shown.toString(y_mm, 'f', 1), where));
  return true;
}

bool Document::moveTarget(int id, double x_mm, double y_mm, QString* said) {
  Phantom p = session_.phantom;
  for (Target& t : p.targets) {
    if (t.id == id) {
      t.depth_mm = x_mm;
      t.y_mm = y_mm;
      t.has_slope = false;
    }
  }
  if (p.scene.tissue.layerAt(x_mm) < 0) {
    if (said) *said = tr("target %1 not moved: x = %2 mm is outside the tissue").arg(id).arg(QLocale().toString(x_mm, 'f', 1));
    return false;
  }
  return editPhantom(p, tr("move target %1").arg(id), kKeepSelection, said);
}

bool Document::renameTarget(int id, const QString& name, QString* said) {
  Phantom p = session_.phantom;
  bool found = false;
  for (Target& t : p.targets) {
    if (t.id != id) continue;
    if (t.name == name.toStdString()) return true;
    t.name = name.toStdString();
    found = true;
  }
  if (!found) return false;
  return editPhantom(p, tr("rename target %1").arg(id), kKeepSelection, said);
}

bool Document::deleteTarget(int id, QString* said) {
  Phantom p = session_.phantom;
  const auto it = std::find_if(p.targets.begin(), p.targets.end(), [id](const Target& t) { return t.id == id; });
  if (it == p.targets.end()) {
    if (said) *said = tr("no target selected");
    return false;
  }
  p.targets.erase(it);
  QString error;
  const bool ok = editPhantom(p, tr("delete target %1").arg(id), kKeepSelection, &error);
  if (said) *said = ok ? tr("deleted target %1").arg(id) : error;
  return ok;
}

void Document::keepRun(RunTrace run) {
  session_.runs.push_back(std::move(run));
  if (session_.runs.size() > kMaxKeptRuns) session_.runs.erase(session_.runs.begin());
  emit runsChanged();
  setRunsDirty(true);
}

void Document::setStudyResults(std::vector<StudyResultRow> rows) {
  session_.study = std::move(rows);
  emit resultsChanged();
  setRunsDirty(true);
}

void Document::setCampaignResults(std::vector<CampaignResultRow> rows) {
  session_.campaign = std::move(rows);
  emit resultsChanged();
  setRunsDirty(true);
}

void Document::clearKeptRuns() {
  if (!session_.runs.empty()) undo_->push(new ClearRunsCommand(this));
}

void Document::applyPart(const PhantomPart& part) {
  // The kept runs remember the scene they were made with once it is not the phantom's.
  for (RunTrace& r : session_.runs) {
    if (!r.scene && part.phantom.scene != session_.phantom.scene) r.scene = session_.phantom.scene;
    if (r.scene && *r.scene == part.phantom.scene) r.scene.reset();
  }
  session_.phantom = part.phantom;
  const bool selection = session_.selected_target != part.selected;
  session_.selected_target = part.selected;
  emit phantomChanged();
  if (selection) emit selectionChanged(part.selected);
}

void Document::applyPart(const ControllerPart& part) {
  session_.task = part.task;
  session_.controller = part.settings;
  emit controllerChanged();
}

void Document::selectTarget(int id) {
  if (id == session_.selected_target || !session_.phantom.findTarget(id)) return;
  session_.selected_target = id;
  emit selectionChanged(id);
}

}  // namespace needlelab::ui
