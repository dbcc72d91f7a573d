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
#include "document.h"
#include "io/numbers.h"

namespace needlelab::ui {

namespace {

using S = ControllerSettings;

/// Fields edited elsewhere: the kind has its combo box, the name follows the kind and
/// parameters, and regulation is what tells "data" from "data-raw".
bool shownAsField(const SettingField& f) {
  const std::string k = f.key;
  return k != "kind" && k != "name" && k != "regulate";
}

/// Settings only one family of controllers reads.
bool dataOnly(const std::string& k) {
  return k == "regulation_bound_mm" || k == "probe_step_mm" || k == "broyden_min_step_mm";
}
bool modelOnly(const std::string& k) {
  return k == "model_modulus_scale" || k == "fd_epsilon_mm" || k == "min_stretch" ||
         k == "stretch_ascent_mm" || k == "stretch_trust_region_mm";
}
/// The law's inputs, outputs, redundancy and constraints: a section of their own.
bool lawOption(const std::string& k) {
  return k == "inputs" || k == "outputs" || k == "output_weights" || k == "redundancy" ||
         k == "nullspace_gain" || k == "stretch_ascent_mm" || k == "base_budget_mm" ||
         k == "template_budget_mm" || k == "min_stretch" || k == "stretch_trust_region_mm";
}
/// Settings most users keep: behind "More settings".
bool advanced(const std::string& k) {
  return k == "probe_step_mm" || k == "broyden_min_step_mm" || k == "fd_epsilon_mm" ||
         k == "condition_bound" || k == "safety_min_stretch" || k == "max_overshoot_mm" ||
         k == "seed" || k == "process_noise_mm" || k == "process_noise_slope";
}

/// The choices of a text setting (the sensor's can also be typed: "gaussian:0.8").
QStringList choicesOf(const std::string& key) {
  if (key == "sensor") return {"ideal", "gaussian:0.5", "gaussian:1", "ultrasound:1.2:0.1", "fbg:0.0005"};
  if (key == "filter") return {"none", "kalman"};
  if (key == "inputs") {
    return {"insert,base,template", "insert,template", "insert,base", "base,template",
            "insert,bevel", "insert,base,template,bevel"};
  }
  if (key == "outputs") return {"x,y,slope", "x,y", "y,slope", "x,slope"};
  if (key == "redundancy") return {"min-norm", "min-effort", "max-stretch"};
  return {};
}

/// A spin box for a number of modest range, a line edit (strictly parsed) otherwise.
QWidget* numberEditor(const SettingField& f) {
  if (f.min >= 1e-3 - 1e-12 && f.max <= 1e3) {
    auto* spin = new QDoubleSpinBox;
    spin->setRange(f.min, f.max);
    spin->setDecimals(3);
    spin->setSingleStep(f.max <= 2.0 ? 0.05 : 0.1);
    if (*f.unit) spin->setSuffix(QString(" ") + f.unit);
    spin->setKeyboardTracking(false);
    return spin;
  }
  return new QLineEdit;
}

QString tooltip(const SettingField& f) {
  return QString("%1%2\nRange %3 to %4").arg(f.help, *f.unit ? QString(" [%1]").arg(f.unit) : QString())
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
  task_->addItem("point stabilisation", "point");
  task_->addItem("path following", "path");
  task_->setToolTip("Point stabilisation: only the target is given. Path following: the planned "
                    "straight insertion's path, one waypoint per mm");
  form->addRow("Task", task_);
  kind_ = new QComboBox;
  for (const ControllerKind& k : controllerKinds()) {
    kind_->addItem(k.display_name, QString(k.id));
    kind_->setItemData(kind_->count() - 1, k.summary, Qt::ToolTipRole);
  }
  kind_->setToolTip("Which controller steers: data-driven (Broyden) or mechanics-based (a model "
                    "of the needle), or none (the planned straight insertion)");
  form->addRow("Controller", kind_);

  // The run buttons and what the run is doing, first: they are what a user steps with.
  auto* buttons = new QHBoxLayout;
  step_ = new QPushButton("Step");
  run_ = new QPushButton("Run");
  pause_ = new QPushButton("Pause");
  reset_ = new QPushButton("Reset");
  step_->setToolTip("One control step (F10)");
  run_->setToolTip("Step until the run ends (F5; F5 again pauses)");
  pause_->setToolTip("Stop stepping; the run can go on (F5)");
  reset_->setToolTip("Back to the start; the run is kept on the charts for comparison (Shift+F5)");
  step_->setIcon(QIcon(":/icons/step.svg"));
  run_->setIcon(QIcon(":/icons/run.svg"));
  pause_->setIcon(QIcon(":/icons/pause.svg"));
  reset_->setIcon(QIcon(":/icons/reset.svg"));
  for (QPushButton* b : {step_, run_, pause_, reset_}) {
    b->setMinimumWidth(48);
    buttons->addWidget(b);
  }
  outer->addLayout(buttons);
  state_ = new QLabel("idle");
  state_->setToolTip("idle (no step yet), running, paused, or finished with the reason");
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
  jac_button->setText("Jacobians");
  jac_button->setToolTip("The J the controller used, its data-driven estimate and the nominal "
                         "model's J, side by side");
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
  auto* settings_title = new QLabel("Settings");
  settings_title->setFont(bold);
  outer->addWidget(settings_title);
  auto* settings_form = new QFormLayout;
  outer->addLayout(settings_form);
  auto* more_button = new QToolButton;
  more_button->setText("More settings");
  more_button->setToolTip("Exploratory move, Broyden and difference steps, condition bound, "
                          "safety limits, random seed, Kalman process noise");
  more_button->setCheckable(true);
  more_button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  more_button->setArrowType(Qt::RightArrow);
  auto* more = new QWidget;
  auto* more_form = new QFormLayout(more);
  more_form->setContentsMargins(0, 0, 0, 0);
  more->setVisible(false);
  auto* law_button = new QToolButton;
  law_button->setText("Inputs, outputs and constraints");
  law_button->setToolTip("Which inputs and outputs the controller uses, how it resolves "
                         "redundancy, budgets for base and template, a minimum tissue stretch");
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
    auto* label = new QLabel(unit_in_label ? QString("%1 [%2]").arg(f.label, f.unit) : QString(f.label));
    label->setObjectName(QString("label_") + f.key);
    label->setToolTip(tooltip(f));
    editor->setMinimumWidth(60);
    (lawOption(f.key) ? law_form : advanced(f.key) ? more_form : settings_form)->addRow(label, editor);
  }
  speed_ = new QSpinBox;
  speed_->setRange(0, 2000);
  speed_->setValue(40);
  speed_->setSuffix(" ms/step");
  speed_->setToolTip("Pause between steps while running (0: as fast as the simulation goes)");
  settings_form->addRow("Run speed", speed_);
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
  clear_ = new QPushButton("Clear kept runs");
  clear_->setToolTip("Remove the kept runs from the charts and the session (undo with Ctrl+Z)");
  outer->addWidget(clear_);
  outer->addStretch(1);

  connect(step_, &QPushButton::clicked, this, [this] { emit stepRequested(); });
  connect(run_, &QPushButton::clicked, this, [this] { emit runRequested(speed_->value()); });
  connect(pause_, &QPushButton::clicked, this, [this] { emit pauseRequested(); });
  connect(reset_, &QPushButton::clicked, this, [this] { emit resetRequested(); });
  connect(clear_, &QPushButton::clicked, this, [this] { doc_->clearKeptRuns(); });
  connect(task_, &QComboBox::currentIndexChanged, this, [this] { commit("set task"); });
  connect(kind_, &QComboBox::currentIndexChanged, this, [this] { commit("set controller"); });
  connect(doc_, &Document::controllerChanged, this, &ControllerPanel::refresh);
  setRunState(false, false, 0, {});
  refresh();
  // Wide enough for the collapsed sections too (hidden widgets do not count in the hint):
  // the dock never has to cut a row when one is opened.
  const QMargins m = outer->contentsMargins();
  setMinimumWidth(std::max({minimumSizeHint().width(), more->minimumSizeHint().width() + m.left() + m.right(),
                            law->minimumSizeHint().width() + m.left() + m.right()}));
}

void ControllerPanel::setRunState(bool running, bool finished, int steps, const QString& reason) {
  run_->setEnabled(!running && !finished);
  pause_->setEnabled(running);
  step_->setEnabled(!running && !finished);
  QString text;
  if (finished) {
    text = QString("finished after %1 steps: %2").arg(steps).arg(reason);
  } else if (running) {
    text = QString("running (step %1)").arg(steps);
  } else if (steps > 0) {
    text = QString("paused at step %1").arg(steps);
  } else {
    text = "idle: Step (F10) or Run (F5)";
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
  const QString what = QString("set %1").arg(f.label);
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
      spin->setToolTip(QString("%1, the tip's %2\n%3").arg(f.label, names[i], f.help));
      h->addWidget(spin);
      editors_[key + "[" + std::to_string(i) + "]"] = spin;
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, what] { commit(what); });
    }
    return;
  }
  QWidget* editor = nullptr;
  if (std::holds_alternative<bool S::*>(f.member)) {
    auto* box = new QCheckBox;
    connect(box, &QCheckBox::toggled, this, [this, what] { commit(what); });
    editor = box;
  } else if (std::holds_alternative<int S::*>(f.member)) {
    auto* spin = new QSpinBox;
    spin->setRange(static_cast<int>(f.min), static_cast<int>(f.max));
    if (*f.unit) spin->setSuffix(QString(" ") + f.unit);
    spin->setKeyboardTracking(false);
    connect(spin, &QSpinBox::valueChanged, this, [this, what] { commit(what); });
    editor = spin;
  } else if (std::holds_alternative<std::string S::*>(f.member)) {
    auto* combo = new QComboBox;
    combo->addItems(choicesOf(key));
    combo->setEditable(key == "sensor" || key == "inputs" || key == "outputs");
    if (combo->isEditable()) {
      connect(combo->lineEdit(), &QLineEdit::editingFinished, this, [this, what] { commit(what); });
      connect(combo, &QComboBox::activated, this, [this, what] { commit(what); });
    } else {
      connect(combo, &QComboBox::currentIndexChanged, this, [this, what] { commit(what); });
    }
    editor = combo;
  } else if (std::holds_alternative<double S::*>(f.member)) {
    editor = numberEditor(f);
    if (auto* spin = qobject_cast<QDoubleSpinBox*>(editor)) {
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, what] { commit(what); });
    } else {
      connect(static_cast<QLineEdit*>(editor), &QLineEdit::editingFinished, this,
              [this, what] { commit(what); });
    }
  } else {
    auto* line = new QLineEdit;  // the seed
    connect(line, &QLineEdit::editingFinished, this, [this, what] { commit(what); });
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
    const bool relevant = !kind || !((dataOnly(key) && kind->model_based) || (modelOnly(key) && !kind->model_based));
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
              static_cast<QLineEdit*>(e)->setText(QString::number(v, 'g', 12));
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
}

void ControllerPanel::commit(const QString& what) {
  if (refreshing_) return;
  ControllerSettings s = doc_->controller();
  const Task task = task_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  const std::string kind = kind_->currentData().toString().toStdString();
  if (kind != s.kind) {
    // A new kind starts from its defaults; the limits, gains and stopping rules carry over.
    const ControllerKind* k = findControllerKind(kind);
    ControllerSettings fresh;
    fresh.kind = kind;
    fresh = *k->parse(k->name_of(fresh));
    const ControllerSettings old = s;
    s = fresh;
    for (const SettingField& f : controllerSettingFields()) {
      const std::string key = f.key;
      if (key == "kind" || key == "name" || key == "regulate") continue;
      std::visit([&](auto member) { s.*member = old.*member; }, f.member);
    }
  } else {
    for (const SettingField& f : controllerSettingFields()) {
      if (!shownAsField(f)) continue;
      const std::string key = f.key;
      bool bad = false;
      std::visit(
          [&](auto member) {
            auto& v = s.*member;
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
              for (int i = 0; i < 3; ++i) {
                v[i] = static_cast<QDoubleSpinBox*>(editors_.at(key + "[" + std::to_string(i) + "]"))->value();
              }
            } else if constexpr (std::is_same_v<T, bool>) {
              v = static_cast<QCheckBox*>(editors_.at(key))->isChecked();
            } else if constexpr (std::is_same_v<T, int>) {
              v = static_cast<QSpinBox*>(editors_.at(key))->value();
            } else if constexpr (std::is_same_v<T, double>) {
              QWidget* e = editors_.at(key);
              if (auto* spin = qobject_cast<QDoubleSpinBox*>(e)) {
                v = spin->value();
              } else if (const auto d = parseDecimal(static_cast<QLineEdit*>(e)->text().trimmed().toStdString())) {
                v = *d;
              } else {
                bad = true;
              }
            } else if constexpr (std::is_same_v<T, std::string>) {
              v = static_cast<QComboBox*>(editors_.at(key))->currentText().trimmed().toStdString();
            } else {
              bool ok = false;
              const qulonglong seed = static_cast<QLineEdit*>(editors_.at(key))->text().trimmed().toULongLong(&ok);
              if (ok) {
                v = seed;
              } else {
                bad = true;
              }
            }
          },
          f.member);
      if (bad) {
        emit message(QString("%1: not a number").arg(f.label));
        refresh();
        return;
      }
    }
  }
  s.name = controllerName(s);
  QString error;
  if (!doc_->editController(task, s, what, &error)) {
    emit message(error);
    refresh();
  }
}

}  // namespace needlelab::ui
