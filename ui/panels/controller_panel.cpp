#include "panels/controller_panel.h"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QIcon>
#include <QPushButton>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

#include "control/registry.h"
#include "core_words.h"
#include "document.h"
#include "field_words.h"

namespace needlelab::ui {

namespace {

using S = ControllerSettings;

/// Fields edited with the kind: its combo box sets the kind, the name and the regulation.
bool shownAsField(const SettingField& f) { return f.section != SettingSection::kKind; }

/// The labels of a section's fields, for its button's tooltip.
QString sectionLabels(SettingSection section) {
  QStringList labels;
  for (const SettingField& f : controllerSettingFields()) {
    if (f.section == section) labels << coreWord(f.label);
  }
  return labels.join(", ");
}

/// A setting's tooltip: its help, unit and range, and the values it offers with theirs.
QString choicesTooltip(const SettingField& f) {
  QString text;
  if (!f.choices) return text;
  for (const SettingChoice& c : f.choices().values) {
    text += QString("\n%1: %2").arg(QString::fromStdString(c.value), coreWord(c.help.c_str()));
  }
  return text;
}

/// A spin box for a number of modest range, a line edit (strictly parsed) otherwise.
QWidget* numberEditor(const SettingField& f) {
  if (f.min >= 1e-3 - 1e-12 && f.max <= 1e3) {
    auto* spin = new QDoubleSpinBox;
    spin->setRange(f.min, f.max);
    spin->setDecimals(3);
    spin->setSingleStep(f.max <= 2.0 ? 0.05 : 0.1);
    if (*f.unit) spin->setSuffix(" " + coreWord(f.unit));
    spin->setKeyboardTracking(false);
    return spin;
  }
  return new QLineEdit;
}

/// `s` with another kind: the kind's defaults, the limits, gains and stopping rules carried
/// over (the fields the panel shows). `s` itself for an unknown kind.
ControllerSettings withKind(const ControllerSettings& s, const std::string& kind) {
  const ControllerKind* k = findControllerKind(kind);
  if (!k || kind == s.kind) return s;
  ControllerSettings fresh;
  fresh.kind = kind;
  fresh = *k->parse(k->name_of(fresh));
  for (const SettingField& f : controllerSettingFields()) {
    if (!shownAsField(f)) continue;
    std::visit([&](auto member) { fresh.*member = s.*member; }, f.member);
  }
  return fresh;
}

/// A word-wrapped line under a form row that takes the height its text needs at its width: in
/// the scrolling dock the form gives a wrapped label one line, and cuts the rest.
class WrappedNote : public QLabel {
 public:
  void say(const QString& text) {
    setText(text);
    fitHeight();
  }

 protected:
  void resizeEvent(QResizeEvent* e) override {
    QLabel::resizeEvent(e);
    fitHeight();
  }

 private:
  void fitHeight() {
    if (width() <= 0) return;
    const int h = heightForWidth(width());
    if (h > 0 && h != minimumHeight()) setMinimumHeight(h);
  }
};

/// The background of an editor whose setting was refused.
constexpr const char* kRefusedStyle = "background-color: #ffcdcd;";

QString tooltip(const SettingField& f) {
  if (f.choices) return coreWord(f.help) + choicesTooltip(f);
  return ControllerPanel::tr("%1%2\nRange %3 to %4")
      .arg(coreWord(f.help), *f.unit ? QString(" [%1]").arg(coreWord(f.unit)) : QString())
      .arg(f.min).arg(f.max);
}

}  // namespace

ControllerPanel::ControllerPanel(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(6, 4, 6, 4);
  outer->setSpacing(4);
  auto* form = new QFormLayout;
  outer->addLayout(form);
  task_ = new QComboBox;
  task_->addItem(tr("point stabilisation"), "point");
  task_->addItem(tr("path following"), "path");
  task_->setToolTip(tr("Point stabilisation: only the target is given. Path following: the planned "
                    "straight insertion's path, one waypoint per mm"));
  form->addRow(tr("Task"), task_);
  kind_ = new QComboBox;
  for (const ControllerKind& k : controllerKinds()) {
    kind_->addItem(coreWord(k.display_name), QString(k.id));
    kind_->setItemData(kind_->count() - 1, coreWord(k.summary), Qt::ToolTipRole);
  }
  QStringList families;
  for (const ControllerFamilyInfo& f : controllerFamilies()) {
    families << QString("%1: %2").arg(coreWord(f.display_name), coreWord(f.summary));
  }
  kind_->setToolTip(tr("Which controller steers.") + "\n" + families.join("\n"));
  form->addRow(tr("Controller"), kind_);
  form->addRow(refusalNote("kind"));

  // The run buttons and what the run is doing, first: they are what a user steps with.
  auto* buttons = new QHBoxLayout;
  step_ = new QPushButton(tr("Step"));
  run_ = new QPushButton(tr("Run"));
  pause_ = new QPushButton(tr("Pause"));
  reset_ = new QPushButton(tr("Reset"));
  step_->setToolTip(tr("One control step (F10)"));
  run_->setToolTip(tr("Step until the run ends (F5; F5 again pauses)"));
  pause_->setToolTip(tr("Stop stepping; the run can go on (F5)"));
  reset_->setToolTip(tr("Back to the start; the run is kept on the charts for comparison (Shift+F5)"));
  step_->setIcon(QIcon(":/icons/step.svg"));
  run_->setIcon(QIcon(":/icons/run.svg"));
  pause_->setIcon(QIcon(":/icons/pause.svg"));
  reset_->setIcon(QIcon(":/icons/reset.svg"));
  for (QPushButton* b : {step_, run_, pause_, reset_}) {
    b->setMinimumWidth(48);
    buttons->addWidget(b);
  }
  outer->addLayout(buttons);
  state_ = new QLabel(tr("idle"));
  state_->setToolTip(tr("idle (no step yet), running, paused, or finished with the reason"));
  QFont bold = state_->font();
  bold.setBold(true);
  state_->setFont(bold);
  state_->setWordWrap(true);
  outer->addWidget(state_);
  live_ = new QLabel;
  QFont mono("monospace");
  mono.setStyleHint(QFont::Monospace);
  mono.setPointSizeF(8.5);
  live_->setFont(mono);
  live_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  live_->setWordWrap(true);
  outer->addWidget(live_);
  auto* jac_button = new QToolButton;
  jac_button->setObjectName("jacobians_toggle");
  jac_button->setText(tr("Jacobians"));
  jac_button->setToolTip(tr("The J the controller used, its data-driven estimate and the nominal "
                         "model's J, one under another"));
  jac_button->setCheckable(true);
  jac_button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  jac_button->setArrowType(Qt::RightArrow);
  jacobians_ = new QLabel;
  jacobians_->setFont(mono);
  jacobians_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  jacobians_->setVisible(false);
  outer->addWidget(jac_button);
  outer->addWidget(jacobians_);
  connect(jac_button, &QToolButton::toggled, this, [this, jac_button](bool open) {
    jacobians_->setVisible(open);
    jac_button->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
  });

  // The settings, from the field table; the advanced ones in sections that open.
  auto* settings_title = new QLabel(tr("Settings"));
  settings_title->setFont(bold);
  outer->addWidget(settings_title);
  auto* settings_form = new QFormLayout;
  outer->addLayout(settings_form);
  auto* more_button = new QToolButton;
  more_button->setText(tr("More settings"));
  more_button->setToolTip(sectionLabels(SettingSection::kAdvanced));
  more_button->setCheckable(true);
  more_button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  more_button->setArrowType(Qt::RightArrow);
  auto* more = new QWidget;
  auto* more_form = new QFormLayout(more);
  more_form->setContentsMargins(0, 0, 0, 0);
  more->setVisible(false);
  auto* law_button = new QToolButton;
  law_button->setText(tr("Inputs, outputs and constraints"));
  law_button->setToolTip(sectionLabels(SettingSection::kLaw));
  law_button->setCheckable(true);
  law_button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  law_button->setArrowType(Qt::RightArrow);
  auto* law = new QWidget;
  auto* law_form = new QFormLayout(law);
  law_form->setContentsMargins(0, 0, 0, 0);
  law->setVisible(false);
  for (const SettingField& f : controllerSettingFields()) {
    if (!shownAsField(f)) continue;
    addField(f, this);
    QWidget* editor = editors_.count(f.key) ? editors_.at(f.key) : editors_.at(std::string(f.key) + "[0]")->parentWidget();
    // A text field has no suffix to show the unit: the label carries it ("Lateral step bound [mm]").
    const bool unit_in_label = *f.unit && qobject_cast<QLineEdit*>(editor) != nullptr;
    auto* label = new QLabel(unit_in_label ? QString("%1 [%2]").arg(coreWord(f.label), coreWord(f.unit)) : coreWord(f.label));
    label->setObjectName(QString("label_") + f.key);
    label->setToolTip(tooltip(f));
    editor->setMinimumWidth(60);
    QFormLayout* section_form = f.section == SettingSection::kLaw        ? law_form
                                : f.section == SettingSection::kAdvanced ? more_form
                                                                         : settings_form;
    section_form->addRow(label, editor);
    section_form->addRow(refusalNote(f.key));  // why the setting was refused, right under it
  }
  speed_ = new QSpinBox;
  speed_->setRange(0, 2000);
  speed_->setValue(40);
  speed_->setSuffix(" ms/step");
  speed_->setToolTip(tr("Pause between steps while running (0: as fast as the simulation goes)"));
  settings_form->addRow(tr("Run speed"), speed_);
  auto* sections = new QFormLayout;
  sections->addRow(more_button);
  outer->addLayout(sections);
  outer->addWidget(more);
  auto* law_row = new QFormLayout;
  law_row->addRow(law_button);
  outer->addLayout(law_row);
  outer->addWidget(law);
  for (const auto& pair : {std::pair{more_button, more}, std::pair{law_button, law}}) {
    // Copies, not structured bindings: clang 14 cannot capture those in a lambda.
    QToolButton* button = pair.first;
    QWidget* section = pair.second;
    connect(button, &QToolButton::toggled, this, [section, button](bool open) {
      section->setVisible(open);
      button->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
    });
  }
  clear_ = new QPushButton(tr("Clear kept runs"));
  clear_->setToolTip(tr("Remove the kept runs from the charts and the session (undo with Ctrl+Z)"));
  outer->addWidget(clear_);
  outer->addStretch(1);

  connect(step_, &QPushButton::clicked, this, [this] { emit stepRequested(); });
  connect(run_, &QPushButton::clicked, this, [this] { emit runRequested(speed_->value()); });
  connect(pause_, &QPushButton::clicked, this, [this] { emit pauseRequested(); });
  connect(reset_, &QPushButton::clicked, this, [this] { emit resetRequested(); });
  connect(clear_, &QPushButton::clicked, this, [this] { doc_->clearKeptRuns(); });
  connect(task_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("set task"), "task"); });
  connect(kind_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("set controller"), "kind"); });
  connect(doc_, &Document::controllerChanged, this, &ControllerPanel::refresh);
  // Undo, redo, another document: what was refused before is history.
  connect(doc_, &Document::historyMoved, this, [this] {
    refusals_.clear();
    refresh();
  });
  setRunState(false, false, 0, {});
  refresh();
  // Wide enough for the collapsed sections too (hidden widgets do not count in the hint):
  // the dock never has to cut a row when one is opened.
  const QMargins m = outer->contentsMargins();
  setMinimumWidth(std::max({minimumSizeHint().width(), more->minimumSizeHint().width() + m.left() + m.right(),
                            law->minimumSizeHint().width() + m.left() + m.right()}));
}

QLabel* ControllerPanel::refusalNote(const std::string& key) {
  auto* note = new WrappedNote;
  note->setObjectName(QString::fromStdString("refusal_" + key));
  note->setWordWrap(true);
  note->setTextInteractionFlags(Qt::TextSelectableByMouse);
  note->setStyleSheet("QLabel { color: #b00020; }");
  note->setVisible(false);
  notes_[key] = note;
  return note;
}

void ControllerPanel::setRunState(bool running, bool finished, int steps, const QString& reason) {
  run_->setEnabled(!running && !finished);
  pause_->setEnabled(running);
  step_->setEnabled(!running && !finished);
  QString text;
  if (finished) {
    text = tr("finished after %1 steps: %2").arg(steps).arg(reason);
  } else if (running) {
    text = tr("running (step %1)").arg(steps);
  } else if (steps > 0) {
    text = tr("paused at step %1").arg(steps);
  } else {
    text = tr("idle: Step (F10) or Run (F5)");
  }
  state_->setText(text);
  state_->setStyleSheet(finished ? (reason.startsWith("goal") ? "color: #1a7f37" : "color: #b00020")
                                 : QString());
}

QString ControllerPanel::stateText() const { return state_->text(); }
void ControllerPanel::setJacobiansText(const QString& text) { jacobians_->setText(text); }
QString ControllerPanel::jacobiansText() const { return jacobians_->text(); }

void ControllerPanel::addField(const SettingField& f, QWidget*) {
  const std::string key = f.key;
  const QString what = tr("set %1").arg(coreWord(f.label));
  if (std::holds_alternative<Eigen::Vector3d S::*>(f.member)) {
    auto* row = new QWidget;
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    const char* names[3] = {"x", "y", "slope"};
    for (int i = 0; i < 3; ++i) {
      auto* spin = new QDoubleSpinBox;
      spin->setRange(f.min, f.max);
      spin->setDecimals(3);
      spin->setSingleStep(0.05);
      spin->setMinimumWidth(64);
      spin->setKeyboardTracking(false);
      spin->setToolTip(tr("%1, the tip's %2\n%3").arg(coreWord(f.label), names[i], coreWord(f.help)));
      h->addWidget(spin);
      editors_[key + "[" + std::to_string(i) + "]"] = spin;
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, what, key] { commit(what, key); });
    }
    return;
  }
  QWidget* editor = nullptr;
  if (std::holds_alternative<bool S::*>(f.member)) {
    auto* box = new QCheckBox;
    connect(box, &QCheckBox::toggled, this, [this, what, key] { commit(what, key); });
    editor = box;
  } else if (std::holds_alternative<int S::*>(f.member)) {
    auto* spin = new QSpinBox;
    spin->setRange(static_cast<int>(f.min), static_cast<int>(f.max));
    if (*f.unit) spin->setSuffix(" " + coreWord(f.unit));
    spin->setKeyboardTracking(false);
    connect(spin, &QSpinBox::valueChanged, this, [this, what, key] { commit(what, key); });
    editor = spin;
  } else if (std::holds_alternative<std::string S::*>(f.member)) {
    auto* combo = new QComboBox;
    const SettingChoices choices = f.choices ? f.choices() : SettingChoices{};
    for (const SettingChoice& c : choices.values) {
      combo->addItem(QString::fromStdString(c.value));
      combo->setItemData(combo->count() - 1, coreWord(c.help.c_str()), Qt::ToolTipRole);
    }
    combo->setEditable(choices.open);
    if (combo->isEditable()) {
      connect(combo->lineEdit(), &QLineEdit::editingFinished, this, [this, what, key] { commit(what, key); });
      connect(combo, &QComboBox::activated, this, [this, what, key] { commit(what, key); });
    } else {
      connect(combo, &QComboBox::currentIndexChanged, this, [this, what, key] { commit(what, key); });
    }
    editor = combo;
  } else if (std::holds_alternative<double S::*>(f.member)) {
    editor = numberEditor(f);
    if (auto* spin = qobject_cast<QDoubleSpinBox*>(editor)) {
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, what, key] { commit(what, key); });
    } else {
      connect(static_cast<QLineEdit*>(editor), &QLineEdit::editingFinished, this,
              [this, what, key] { commit(what, key); });
    }
  } else {
    auto* line = new QLineEdit;  // the seed
    connect(line, &QLineEdit::editingFinished, this, [this, what, key] { commit(what, key); });
    editor = line;
  }
  editor->setToolTip(tooltip(f));
  editors_[key] = editor;
}

QWidget* ControllerPanel::fieldEditor(const std::string& key) const {
  const auto it = editors_.find(key);
  return it == editors_.end() ? nullptr : it->second;
}

int ControllerPanel::runIntervalMs() const { return speed_->value(); }
void ControllerPanel::setLiveText(const QString& text) { live_->setText(text); }
QString ControllerPanel::liveText() const { return live_->text(); }

void ControllerPanel::refresh() {
  refreshing_ = true;
  const ControllerSettings& s = doc_->controller();
  task_->setCurrentIndex(doc_->task() == Task::kPathFollowing ? 1 : 0);
  kind_->setCurrentIndex(std::max(0, kind_->findData(QString::fromStdString(s.kind))));
  const ControllerKind* kind = findControllerKind(s.kind);
  for (const SettingField& f : controllerSettingFields()) {
    if (!shownAsField(f)) continue;
    const std::string key = f.key;
    const bool relevant = !kind || familyReadsSetting(kind->family, key);
    std::visit(
        [&](auto member) {
          const auto& v = s.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
            for (int i = 0; i < 3; ++i) {
              static_cast<QDoubleSpinBox*>(editors_.at(key + "[" + std::to_string(i) + "]"))->setValue(v[i]);
            }
          } else if constexpr (std::is_same_v<T, bool>) {
            static_cast<QCheckBox*>(editors_.at(key))->setChecked(v);
          } else if constexpr (std::is_same_v<T, int>) {
            static_cast<QSpinBox*>(editors_.at(key))->setValue(v);
          } else if constexpr (std::is_same_v<T, double>) {
            QWidget* e = editors_.at(key);
            if (auto* spin = qobject_cast<QDoubleSpinBox*>(e)) {
              spin->setValue(v);
            } else {
              static_cast<QLineEdit*>(e)->setText(editableNumber(v, 12));
            }
          } else if constexpr (std::is_same_v<T, std::string>) {
            auto* combo = static_cast<QComboBox*>(editors_.at(key));
            const QString text = QString::fromStdString(v);
            if (combo->findText(text) < 0) combo->addItem(text);
            combo->setCurrentIndex(combo->findText(text));
          } else {
            static_cast<QLineEdit*>(editors_.at(key))->setText(QString::number(v));
          }
        },
        f.member);
    if (QWidget* e = fieldEditor(key)) e->setEnabled(relevant);
    if (QWidget* e = fieldEditor(key + "[0]")) e->parentWidget()->setEnabled(relevant);
  }
  refreshing_ = false;
  judgeRefusals();
  showRefusals();
}

void ControllerPanel::commit(const QString& what, const std::string& key) {
  if (refreshing_) return;
  ControllerSettings s = doc_->controller();
  const Task task = task_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  const std::string kind = kind_->currentData().toString().toStdString();
  if (kind != s.kind) {
    // A new kind starts from its defaults; the limits, gains and stopping rules carry over.
    s = withKind(s, kind);
  } else {
    for (const SettingField& f : controllerSettingFields()) {
      if (!shownAsField(f)) continue;
      const std::string field = f.key;
      bool bad = false;
      std::visit(
          [&](auto member) {
            auto& v = s.*member;
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
              for (int i = 0; i < 3; ++i) {
                v[i] = static_cast<QDoubleSpinBox*>(editors_.at(field + "[" + std::to_string(i) + "]"))->value();
              }
            } else if constexpr (std::is_same_v<T, bool>) {
              v = static_cast<QCheckBox*>(editors_.at(field))->isChecked();
            } else if constexpr (std::is_same_v<T, int>) {
              v = static_cast<QSpinBox*>(editors_.at(field))->value();
            } else if constexpr (std::is_same_v<T, double>) {
              QWidget* e = editors_.at(field);
              if (auto* spin = qobject_cast<QDoubleSpinBox*>(e)) {
                v = spin->value();
              } else if (const auto d = typedNumber(static_cast<QLineEdit*>(e)->text())) {
                v = *d;
              } else {
                bad = true;
              }
            } else if constexpr (std::is_same_v<T, std::string>) {
              v = static_cast<QComboBox*>(editors_.at(field))->currentText().trimmed().toStdString();
            } else {
              bool ok = false;
              const qulonglong seed = static_cast<QLineEdit*>(editors_.at(field))->text().trimmed().toULongLong(&ok);
              if (ok) {
                v = seed;
              } else {
                bad = true;
              }
            }
          },
          f.member);
      if (bad) {
        // Kept as typed: it stays refused until the field gets a number.
        const QString typed = static_cast<QLineEdit*>(editors_.at(field))->text().trimmed();
        refusals_[field] = {typed.toStdString(), notANumberInWords("controller." + field, typed)};
        emit message(refusals_[field].why);
        said_refusal_ = true;
        refresh();
        return;
      }
    }
  }
  s.name = controllerName(s);
  // An edit that changes nothing keeps the setting's refusal: an editable list fires twice on
  // Return, the second time with the value in force the refused first commit put back.
  const Task current = doc_->task();
  if (s == doc_->controller() && task == current && refusals_.count(key)) return;
  // The setting's earlier refusal goes with this edit; a taken edit refreshes without it.
  refusals_.erase(key);
  QString error;
  if (!doc_->editController(task, s, what, &error)) {
    const SettingField* f = controllerSettingField(key);
    refusals_[key] = {key == "kind" ? s.kind : f ? controllerFieldText(s, *f) : std::string(),
                      refusalInWords(validateControllerSettings(s))};
    emit message(error);
    said_refusal_ = true;
    refresh();
    return;
  }
  if (said_refusal_) emit message(QString());  // the status bar's refusal is history
  said_refusal_ = false;
  showRefusals();  // also when the edit changed nothing (no refresh then)
}

void ControllerPanel::judgeRefusals() {
  for (auto it = refusals_.begin(); it != refusals_.end();) {
    ControllerSettings tried = doc_->controller();
    std::string why;
    if (it->first == "kind") {
      tried = withKind(tried, it->second.typed);
    } else if (it->first == "task" || !setControllerField(tried, it->first, it->second.typed, why)) {
      ++it;  // not a number (or nothing to try): refused whatever else is set
      continue;
    }
    const std::string problem = validateControllerSettings(tried);
    if (problem.empty()) {
      it = refusals_.erase(it);  // it would be taken now: the message no longer holds
      continue;
    }
    it->second.why = refusalInWords(problem);
    ++it;
  }
}

QWidget* ControllerPanel::editorOf(const std::string& key) const {
  if (key == "kind") return kind_;
  if (key == "task") return task_;
  if (QWidget* e = fieldEditor(key)) return e;
  QWidget* first = fieldEditor(key + "[0]");
  return first ? first->parentWidget() : nullptr;
}

void ControllerPanel::showRefusals() {
  // Each refusal under its setting's row.
  for (const auto& [key, note] : notes_) {
    const auto it = refusals_.find(key);
    note->setVisible(it != refusals_.end());
    static_cast<WrappedNote*>(note)->say(it == refusals_.end() ? QString() : "✖ " + it->second.why);
  }
  // Each editor marked while its setting is refused: tinted, the reason in its tooltip.
  std::vector<std::string> keys = {"kind", "task"};
  for (const SettingField& f : controllerSettingFields()) {
    if (shownAsField(f)) keys.push_back(f.key);
  }
  for (const std::string& key : keys) {
    QWidget* e = editorOf(key);
    if (!e) continue;
    const auto it = refusals_.find(key);
    const bool refused = it != refusals_.end();
    if (!e->property("plain_tooltip").isValid()) e->setProperty("plain_tooltip", e->toolTip());
    const QString plain = e->property("plain_tooltip").toString();
    if (e->property("refused").toBool() != refused) {
      e->setStyleSheet(refused ? kRefusedStyle : "");
      e->setProperty("refused", refused);
    }
    e->setToolTip(refused ? plain + "\n\n✖ " + it->second.why : plain);
  }
}

QString ControllerPanel::refusalText() const {
  QStringList lines;
  for (const auto& [key, refusal] : refusals_) lines << "✖ " + refusal.why;
  return lines.join("\n");
}

QLabel* ControllerPanel::refusalLabel(const std::string& key) const {
  const auto it = notes_.find(key);
  return it == notes_.end() ? nullptr : it->second;
}

}  // namespace needlelab::ui
