#include "session_controller.h"

#include <functional>

#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLockFile>
#include <QMenu>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <algorithm>

#include "dialogs.h"
#include "document.h"
#include "help.h"
#include "io/atomic_file.h"
#include "io/phantom_file.h"
#include "io/session_file.h"
#include "simulation_presenter.h"

namespace needlelab::ui {

namespace {

constexpr int kAutosaveDefaultS = 60;  ///< Autosave of unsaved work, seconds (setting autosave/interval_s).
constexpr int kMaxRecentFiles = 8;
constexpr const char* kSessionFilter = QT_TRANSLATE_NOOP("needlelab::ui::SessionController", "NeedleLab session (*.nlsession)");
constexpr const char* kOpenSessionFilter = QT_TRANSLATE_NOOP("needlelab::ui::SessionController", "NeedleLab session (*.nlsession *.json)");
constexpr const char* kPhantomFilter = QT_TRANSLATE_NOOP("needlelab::ui::SessionController", "Phantom (*.json)");

}  // namespace

SessionController::SessionController(Document& doc, SimulationPresenter& sim, QWidget* window,
                                     const std::unique_ptr<Dialogs>& dialogs)
    : doc_(doc), sim_(sim), window_(window), dialogs_(dialogs) {
  // This window's claim on its recovery file: a lock file that Qt recognises as stale once
  // the process is gone (same host), so that another window never takes a live one's work.
  // Taken by the first autosave, before it writes: a window that never autosaves (a
  // screenshot, a test) leaves no recovery folder in the user's data directory.
  recovery_lock_ = std::make_unique<QLockFile>(recoveryFile() + ".lock");
  recovery_lock_->setStaleLockTime(0);  // stale only when its process is gone, never by age
  autosave_timer_ = new QTimer(this);
  connect(autosave_timer_, &QTimer::timeout, this, &SessionController::autosaveNow);
  if (autosaveIntervalS() > 0) autosave_timer_->start(autosaveIntervalS() * 1000);
}

SessionController::~SessionController() { removeRecoveryFile(); }

bool SessionController::hasUnsavedChanges() const { return doc_.isModified() || sim_.hasUnsavedSteps(); }

QString SessionController::documentName() const {
  return !doc_.filePath().isEmpty() ? QFileInfo(doc_.filePath()).fileName()
         : !example_title_.isEmpty() ? tr("example: %1").arg(example_title_)
                                     : QString::fromStdString(doc_.phantom().name);
}

Session SessionController::session() const {
  Session s = doc_.session();
  if (std::optional<RunTrace> live = sim_.liveTrace()) s.runs.push_back(std::move(*live));  // in progress
  return s;
}

void SessionController::replaceDocument(Session s, const QString& file_path) {
  sim_.discardLiveRun();  // the old run belongs to the old document
  doc_.replace(std::move(s), file_path);
}

// ---------------------------------------------------------------------------------------
// Opening and saving

bool SessionController::loadPhantomFile(const QString& file, QString* error) {
  try {
    Phantom p = loadPhantom(file.toStdString());
    Session s;
    s.selected_target = p.targets.empty() ? -1 : p.targets.back().id;
    s.phantom = std::move(p);
    s.task = doc_.task();
    s.controller = doc_.controller();
    replaceDocument(std::move(s), {});
    example_title_.clear();
    emit opened();
    emit phantomOpened(file);
    addRecentFile(file);
    emit message(tr("opened phantom %1").arg(file));
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    emit message(e.what());
    return false;
  }
}

bool SessionController::openSession(const QString& file, QString* error) {
  Session s;
  std::vector<std::string> problems;  // a damaged results table: left out, the rest opened
  try {
    s = loadSession(file.toStdString(), &problems);
  } catch (const std::exception& e) {
    // The current work stays as it is.
    if (error) *error = e.what();
    emit message(tr("could not open session: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  replaceDocument(std::move(s), file);
  example_title_.clear();
  emit opened();
  addRecentFile(file);
  emit message(tr("opened session %1").arg(file));
  if (!problems.empty()) {
    QStringList said;
    for (const std::string& p : problems) said << QString::fromStdString(p);
    dialogs_->warn(window_, tr("Open session"), tr("The session was opened without a damaged table:\n%1").arg(said.join("\n")));
  }
  return true;
}

namespace {
/// Reads a compiled-in resource and hands its text and file name to `parse`; false with the
/// reason (the resource, or the parser's message naming the field) in `error`.
bool parseResource(const QString& resource, QString* error,
                   const std::function<void(const std::string& text, const std::string& name)>& parse) {
  QFile f(resource);
  if (!f.open(QIODevice::ReadOnly)) {
    if (error) *error = SessionController::tr("%1: cannot be read").arg(resource);
    return false;
  }
  try {
    parse(f.readAll().toStdString(), QFileInfo(resource).fileName().toStdString());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}
}  // namespace

bool SessionController::newSession(QString* error) {
  Session s;
  if (!parseResource(":/phantoms/prostate.json", error,
                     [&](const std::string& text, const std::string& name) { s.phantom = parsePhantom(text, name); })) {
    return false;
  }
  s.selected_target = s.phantom.targets.empty() ? -1 : s.phantom.targets.back().id;
  replaceDocument(std::move(s), {});
  example_title_.clear();
  emit opened();
  emit titleChanged();
  emit message(tr("new session on the bundled prostate phantom"));
  return true;
}

bool SessionController::openExample(const QString& resource, QString* error) {
  Session s;
  if (!parseResource(resource, error,
                     [&](const std::string& text, const std::string& name) { s = parseSession(text, name); })) {
    return false;
  }
  // Not a file of the user's: Save asks where to keep it.
  replaceDocument(std::move(s), {});
  example_title_ = exampleTitle(resource);
  emit opened();
  emit titleChanged();
  emit message(tr("opened example: %1").arg(example_title_));
  return true;
}

bool SessionController::saveSessionTo(const QString& file, QString* error) {
  try {
    saveSession(session(), file.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    emit message(e.what());
    return false;
  }
  sim_.markSaved();
  doc_.markSaved(file);
  removeRecoveryFile();  // saved: nothing to recover
  addRecentFile(file);
  emit titleChanged();
  emit message(tr("session saved to %1").arg(file));
  return true;
}

void SessionController::newSessionInteractive() {
  if (!maybeSave(tr("New session"))) return;
  QString err;
  if (!newSession(&err)) dialogs_->warn(window_, tr("New session"), err);
}

void SessionController::openPhantomInteractive() {
  if (!maybeSave(tr("Open a phantom"))) return;
  const QString f = dialogs_->openFile(window_, tr("Open phantom"), tr(kPhantomFilter));
  QString err;
  if (!f.isEmpty() && !loadPhantomFile(f, &err)) dialogs_->warn(window_, tr("Open phantom"), err);
}

void SessionController::openSessionInteractive() {
  if (!maybeSave(tr("Open a session"))) return;
  const QString f = dialogs_->openFile(window_, tr("Open session"), tr(kOpenSessionFilter));
  QString err;
  if (!f.isEmpty() && !openSession(f, &err)) dialogs_->warn(window_, tr("Open session"), err);
}

void SessionController::openExampleInteractive(const QString& resource) {
  if (!maybeSave(tr("Open an example"))) return;
  QString err;
  if (!openExample(resource, &err)) dialogs_->warn(window_, tr("Open example"), err);
}

void SessionController::save() {
  QString err;
  if (doc_.filePath().isEmpty()) {
    saveAs();
  } else if (!saveSessionTo(doc_.filePath(), &err)) {
    dialogs_->warn(window_, tr("Save session"), err);
  }
}

bool SessionController::saveAs() {
  const QString f = dialogs_->saveFile(window_, tr("Save session"), doc_.filePath(), tr(kSessionFilter));
  if (f.isEmpty()) return false;
  QString err;
  if (!saveSessionTo(f, &err)) {
    dialogs_->warn(window_, tr("Save session"), err);
    return false;
  }
  return true;
}

bool SessionController::maybeSave(const QString& why) {
  if (!hasUnsavedChanges()) return true;
  switch (dialogs_->askToSave(window_, tr("%1: save the changes to the current session first?").arg(why))) {
    case Dialogs::Answer::kCancel: return false;
    case Dialogs::Answer::kDiscard: return true;
    case Dialogs::Answer::kSave: {
      QString err;
      if (!doc_.filePath().isEmpty()) {
        if (saveSessionTo(doc_.filePath(), &err)) return true;
        dialogs_->warn(window_, tr("Save session"), err);
        return false;
      }
      return saveAs();
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------
// Recent files

void SessionController::setRecentMenu(QMenu* menu) {
  recent_menu_ = menu;
  rebuildRecentMenu();
}

void SessionController::rebuildRecentMenu() {
  if (!recent_menu_) return;
  recent_menu_->clear();
  const QStringList files = QSettings().value("recentFiles").toStringList();
  for (const QString& f : files) {
    recent_menu_->addAction(f, this, [this, f] {
      if (!maybeSave(tr("Open %1").arg(QFileInfo(f).fileName()))) return;
      QString err;
      const bool ok = f.endsWith(".nlsession") ? openSession(f, &err) : loadPhantomFile(f, &err);
      if (!ok) dialogs_->warn(window_, tr("Open"), err);
    });
  }
  recent_menu_->setEnabled(!files.isEmpty());
}

void SessionController::addRecentFile(const QString& file) {
  QSettings settings;
  QStringList files = settings.value("recentFiles").toStringList();
  const QString path = QFileInfo(file).absoluteFilePath();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecentFiles) files.removeLast();
  settings.setValue("recentFiles", files);
  rebuildRecentMenu();
}

// ---------------------------------------------------------------------------------------
// Autosave and recovery

QString SessionController::recoveryDirectory() {
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
}

QString SessionController::recoveryFileOf(qint64 pid) {
  return recoveryDirectory() + QString("/session-%1.nlsession").arg(pid);
}

QString SessionController::recoveryFile() const { return recoveryFileOf(QCoreApplication::applicationPid()); }

int SessionController::autosaveIntervalS() {
  return std::clamp(QSettings().value("autosave/interval_s", kAutosaveDefaultS).toInt(), 0, 86400);
}

void SessionController::removeRecoveryFile() {
  QFile::remove(recoveryFile());
  QFile::remove(recoveryFile() + ".origin");
}

void SessionController::autosaveNow() {
  if (!hasUnsavedChanges()) {
    removeRecoveryFile();
    return;
  }
  try {
    QDir().mkpath(recoveryDirectory());
    if (!recovery_lock_->isLocked()) (void)recovery_lock_->tryLock(0);
    writeFileAtomically(recoveryFile().toStdString(), sessionToJson(session()));
    writeFileAtomically((recoveryFile() + ".origin").toStdString(), doc_.filePath().toStdString());
  } catch (const std::exception& e) {
    emit message(tr("autosave failed: %1").arg(QString::fromUtf8(e.what())));
  }
}

bool SessionController::offerRecovery() {
  bool recovered = false;
  const QDir dir(recoveryDirectory());
  for (const QFileInfo& f : dir.entryInfoList({"session-*.nlsession"}, QDir::Files, QDir::Time)) {
    bool ok = false;
    const qint64 pid = f.completeBaseName().mid(QString("session-").size()).toLongLong(&ok);
    if (!ok || pid == QCoreApplication::applicationPid()) continue;
    if (recovered) continue;  // one at a time: the others stay for the next start
    // Another NeedleLab that is still running holds its lock; a crashed one's lock is stale
    // and taken over here (so two windows starting together do not both offer it).
    QLockFile claim(f.filePath() + ".lock");
    claim.setStaleLockTime(0);
    if (!claim.tryLock(0)) continue;
    QFile origin_file(f.filePath() + ".origin");
    QString origin;
    if (origin_file.open(QIODevice::ReadOnly)) origin = QString::fromUtf8(origin_file.readAll());
    const QString what = origin.isEmpty() ? tr("an unsaved session") : origin;
    if (dialogs_->confirm(window_, tr("Recover unsaved work"),
                          tr("NeedleLab did not close normally. Recover the work on %1 "
                             "autosaved at %2?")
                              .arg(what, f.lastModified().toString("yyyy-MM-dd hh:mm:ss")))) {
      try {
        std::vector<std::string> problems;  // a damaged results table is left out
        Session s = loadSession(f.filePath().toStdString(), &problems);
        replaceDocument(std::move(s), origin);
        doc_.markModified();
        emit opened();
        recovered = true;
        autosaveNow();  // under this window's own name before the old file goes
        emit message(tr("recovered the work autosaved at %1: save it to keep it")
                         .arg(f.lastModified().toString("hh:mm:ss")));
        if (!problems.empty()) {
          QStringList said;
          for (const std::string& p : problems) said << QString::fromStdString(p);
          dialogs_->warn(window_, tr("Recover unsaved work"),
                         tr("The work was recovered without a damaged table:\n%1").arg(said.join("\n")));
        }
      } catch (const std::exception& e) {
        emit message(tr("could not recover: %1").arg(QString::fromUtf8(e.what())));
        continue;  // keep the file for another try
      }
    }
    QFile::remove(f.filePath());
    QFile::remove(f.filePath() + ".origin");
    claim.unlock();  // removes the lock file
  }
  return recovered;
}

}  // namespace needlelab::ui
