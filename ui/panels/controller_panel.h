#pragma once

#include <QWidget>
#include <map>

#include "control/settings.h"
#include "control/task.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QWidget;

namespace needlelab::ui {

class Document;

/// The controller: task, controller kind (from the registry), every setting of
/// controllerSettingFields() with its unit and what it does, the run buttons and the live
/// read-out. A changed setting is an undoable edit of the document; a refused one shows the
/// settings in force again and says why right under the setting, in words ("Prediction horizon
/// must be ≤ 200 mm (got 300 mm)"), its editor marked. One such message per setting: it goes
/// when the setting's next edit is taken, when what was set would be taken now (another
/// setting changed), or on undo, redo and another document.
class ControllerPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ControllerPanel(Document* doc, QWidget* parent = nullptr);

  [[nodiscard]] QComboBox* taskCombo() const { return task_; }
  [[nodiscard]] QComboBox* controllerCombo() const { return kind_; }
  [[nodiscard]] QPushButton* stepButton() const { return step_; }
  [[nodiscard]] QPushButton* runButton() const { return run_; }
  [[nodiscard]] QPushButton* pauseButton() const { return pause_; }
  [[nodiscard]] QPushButton* resetButton() const { return reset_; }
  [[nodiscard]] QPushButton* clearRunsButton() const { return clear_; }
  /// The editor of a setting (QDoubleSpinBox, QSpinBox, QCheckBox, QLineEdit or QComboBox),
  /// by its key; for Kp the three spin boxes are "kp[0]" … "kp[2]".
  [[nodiscard]] QWidget* fieldEditor(const std::string& key) const;
  [[nodiscard]] int runIntervalMs() const;
  void setLiveText(const QString& text);
  [[nodiscard]] QString liveText() const;
  /// The three Jacobians, shown in a section that opens ("Jacobians"), closed at first.
  void setJacobiansText(const QString& text);
  [[nodiscard]] QString jacobiansText() const;
  /// What the run is doing: idle, running, paused, or finished with the reason; the
  /// buttons follow (Run and Step off while running or finished, Pause only while running).
  void setRunState(bool running, bool finished, int steps, const QString& reason);
  [[nodiscard]] QString stateText() const;
  /// The refused settings, one line each; empty when none is.
  [[nodiscard]] QString refusalText() const;
  /// The line under a setting's row (key as fieldEditor's, or "kind") that says why it was
  /// refused; hidden while it is not.
  [[nodiscard]] QLabel* refusalLabel(const std::string& key) const;

 signals:
  void stepRequested();
  void runRequested(int interval_ms);
  void pauseRequested();
  void resetRequested();
  void message(const QString& text);

 private:
  void refresh();
  /// The settings as the widgets show them (kind defaults for a changed kind), after the
  /// setting `key` ("kind" for the controller, "task") was changed.
  void commit(const QString& what, const std::string& key);
  void addField(const SettingField& f, QWidget* container);
  /// Keeps the refusals that what was set would still meet now, in today's words.
  void judgeRefusals();
  void showRefusals();
  /// The editor that shows a setting (for Kp the row of its three spin boxes).
  [[nodiscard]] QWidget* editorOf(const std::string& key) const;

  /// A refused setting: its text as setControllerField reads it, and why, in words.
  struct Refusal {
    std::string typed;
    QString why;
  };
  /// A hidden line for the refusal of `key`, to go right under its row.
  QLabel* refusalNote(const std::string& key);
  std::map<std::string, Refusal> refusals_;
  std::map<std::string, QLabel*> notes_;
  bool said_refusal_ = false;  // the last message sent to the status bar was a refusal
  Document* doc_;
  QComboBox* task_ = nullptr;
  QComboBox* kind_ = nullptr;
  std::map<std::string, QWidget*> editors_;
  QSpinBox* speed_ = nullptr;
  QPushButton *step_ = nullptr, *run_ = nullptr, *pause_ = nullptr, *reset_ = nullptr,
              *clear_ = nullptr;
  QLabel* live_ = nullptr;
  QLabel* jacobians_ = nullptr;
  QLabel* state_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace needlelab::ui
