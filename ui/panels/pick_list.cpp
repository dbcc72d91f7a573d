#include "panels/pick_list.h"

#include <QCheckBox>
#include <QEvent>
#include <QFrame>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QScreen>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>

#include "control/registry.h"
#include "control/sensor.h"
#include "core_words.h"
#include "study/variation.h"

namespace needlelab::ui {

namespace {

/// The widest a problem beside the list is drawn (px).
constexpr int kProblemWidth = 300;

/// The colons a parameter of this hint holds: at least (its optional parts, in brackets,
/// left out) and at most.
std::pair<int, int> colonRange(const QString& hint) {
  QString required = hint;
  required.remove(QRegularExpression(QStringLiteral("\\[[^\\]]*\\]")));
  QString all = hint;
  all.remove('[').remove(']');
  return {static_cast<int>(required.count(':')), static_cast<int>(all.count(':'))};
}

}  // namespace

std::vector<PickList::Entry> PickList::controllerEntries() {
  std::vector<Entry> out;
  for (const ControllerKind& k : controllerKinds()) {
    // "mech, mech+50, mech-50, mech*S (S > 0)": a name per entry, S its parameter.
    for (QString name : QString::fromUtf8(k.names).split(QStringLiteral(", "))) {
      Entry e;
      e.help = coreWord(k.display_name) + ": " + coreWord(k.summary);
      const qsizetype paren = name.indexOf(QStringLiteral(" ("));
      QString hint;
      if (paren >= 0) {
        hint = name.mid(paren + 2).chopped(1);
        name = name.left(paren);
      }
      const qsizetype star = name.indexOf(QStringLiteral("*S"));
      if (star >= 0) {
        e.before = name.left(star + 1);
        e.param = QStringLiteral("S");
        e.hint = hint;
        e.after = name.mid(star + 2);
      } else {
        e.before = name;
      }
      out.push_back(e);
    }
  }
  return out;
}

std::vector<PickList::Entry> PickList::sensorEntries() {
  std::vector<Entry> out;
  for (const SensorKind& k : sensorKinds()) {
    Entry e;
    e.help = QString::fromUtf8(k.syntax) + ": " + coreWord(k.summary);
    const QString syntax = QString::fromUtf8(k.syntax);
    const qsizetype colon = syntax.indexOf(':');
    if (colon < 0) {
      e.before = syntax;
    } else {
      e.before = syntax.left(colon + 1);
      e.param = syntax.mid(colon + 1);
      // The parameters of its first example ("gaussian:0.5").
      const QString example = QString::fromUtf8(k.examples).section(QStringLiteral(", "), 0, 0);
      if (example.startsWith(e.before)) e.value = example.mid(e.before.size());
    }
    out.push_back(e);
  }
  return out;
}

std::vector<PickList::Entry> PickList::variationEntries() {
  std::vector<Entry> out;
  for (const VariationKind& k : variationKinds()) {
    Entry e;
    const QString syntax = QString::fromUtf8(k.syntax);
    e.before = QString::fromUtf8(k.id) + ':';
    e.param = syntax.mid(e.before.size());
    e.help = syntax + ": " + QString::fromUtf8(k.summary);
    out.push_back(e);
  }
  return out;
}

PickList::PickList(std::vector<Entry> entries, bool exclusive, QWidget* parent)
    : QWidget(parent), exclusive_(exclusive) {
  // The line: the choice, the button that opens the list, and a problem with the choice.
  auto* line = new QHBoxLayout(this);
  line->setContentsMargins(0, 0, 0, 0);
  line->setSpacing(2);
  summary_ = new QLineEdit;
  summary_->setReadOnly(true);
  summary_->setPlaceholderText(tr("none chosen"));
  summary_->setMinimumWidth(80);
  summary_->installEventFilter(this);  // a click on it opens the list too
  open_ = new QToolButton;
  open_->setText(tr("Choose…"));
  open_->setToolTip(tr("Opens the list to check or uncheck entries"));
  problem_ = new QLabel;
  problem_->setObjectName("pick_list_problem");
  problem_->setStyleSheet("QLabel { color: #b00020; }");
  problem_->setWordWrap(false);
  problem_->hide();
  line->addWidget(summary_, 1);
  line->addWidget(open_);
  line->addWidget(problem_);
  setFocusProxy(open_);

  // The list, in a popup: a check box per entry, a parameter field where it has one.
  popup_ = new QFrame(this, Qt::Popup);
  popup_->setFrameShape(QFrame::StyledPanel);
  auto* pl = new QVBoxLayout(popup_);
  pl->setContentsMargins(4, 4, 4, 4);
  auto* area = new QScrollArea;
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  auto* inner = new QWidget;
  auto* grid = new QGridLayout(inner);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setVerticalSpacing(1);
  for (Entry& e : entries) {
    Row r;
    r.box = new QCheckBox(e.label());
    r.box->setToolTip(e.help);
    const int at = static_cast<int>(rows_.size());
    grid->addWidget(r.box, at, 0);
    if (!e.param.isEmpty()) {
      r.param = new QLineEdit(e.value);
      r.param->setPlaceholderText(e.hint.isEmpty() ? e.param : e.hint);
      r.param->setToolTip(tr("%1 of %2").arg(e.param, e.label()));
      r.param->setMaximumWidth(110);
      grid->addWidget(r.param, at, 1);
      // Typing a parameter chooses the entry.
      connect(r.param, &QLineEdit::textEdited, this, [this, at] {
        if (!rows_[at].box->isChecked()) rows_[at].box->setChecked(true);
        update();
      });
    }
    connect(r.box, &QCheckBox::toggled, this, [this, at](bool on) { toggled(at, on); });
    r.entry = std::move(e);
    rows_.push_back(r);
  }
  area->setWidget(inner);
  pl->addWidget(area, 1);
  auto* other_line = new QHBoxLayout;
  other_line->addWidget(new QLabel(tr("Other")));
  other_ = new QLineEdit;
  other_->setPlaceholderText(exclusive_ ? tr("another, typed") : tr("others, comma-separated"));
  other_->setToolTip(tr("What the list does not name, as the command line takes it"));
  other_line->addWidget(other_, 1);
  pl->addLayout(other_line);
  connect(other_, &QLineEdit::textChanged, this, [this](const QString& text) {
    if (exclusive_ && !setting_ && !text.trimmed().isEmpty()) {
      for (Row& r : rows_) {
        const QSignalBlocker block(r.box);
        r.box->setChecked(false);
      }
      order_.clear();
    }
    update();
  });
  connect(open_, &QToolButton::clicked, this, &PickList::openList);
  update();
}

PickList::~PickList() = default;

bool PickList::eventFilter(QObject* watched, QEvent* event) {
  if (watched == summary_ && event->type() == QEvent::MouseButtonPress) {
    openList();
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

void PickList::openList() {
  // Below the line, as wide as its entries (their parameter fields beside them), within the
  // screen.
  popup_->adjustSize();
  QSize size = popup_->sizeHint();
  size.setWidth(std::max(size.width() + 24, 240));
  const QRect screen = this->screen() ? this->screen()->availableGeometry() : QRect(0, 0, 1600, 1000);
  size.setHeight(std::min(size.height(), screen.height() / 2));
  QPoint at = mapToGlobal(QPoint(0, height()));
  if (at.y() + size.height() > screen.bottom()) at.setY(mapToGlobal(QPoint(0, 0)).y() - size.height());
  at.setX(std::clamp(at.x(), screen.left(), std::max(screen.left(), screen.right() - size.width())));
  popup_->setGeometry(QRect(at, size));
  popup_->show();
}

void PickList::toggled(int row, bool on) {
  if (setting_) return;
  order_.erase(std::remove(order_.begin(), order_.end(), row), order_.end());
  if (on) {
    if (exclusive_) {
      for (int i = 0; i < static_cast<int>(rows_.size()); ++i) {
        if (i == row) continue;
        const QSignalBlocker block(rows_[i].box);
        rows_[i].box->setChecked(false);
      }
      order_.clear();
      const QSignalBlocker block(other_);
      other_->clear();
    }
    order_.push_back(row);
  }
  update();
}

QString PickList::valueOf(const Row& r) const {
  if (!r.param) return r.entry.before;
  return r.entry.before + r.param->text().trimmed() + r.entry.after;
}

QStringList PickList::chosen() const {
  QStringList out;
  for (int i : order_) out << valueOf(rows_[i]);
  for (const QString& s : other_->text().split(',', Qt::SkipEmptyParts)) {
    if (!s.trimmed().isEmpty()) out << s.trimmed();
  }
  return out;
}

QString PickList::missingParameters() const {
  QStringList missing;
  for (int i : order_) {
    const Row& r = rows_[i];
    if (r.param && r.param->text().trimmed().isEmpty()) {
      missing << tr("%1: give %2").arg(r.entry.label(), r.entry.param);
    }
  }
  return missing.join("; ");
}

void PickList::setText(const QString& comma_separated) {
  setting_ = true;
  order_.clear();
  for (Row& r : rows_) r.box->setChecked(false);
  QStringList others;
  for (QString item : comma_separated.split(',', Qt::SkipEmptyParts)) {
    item = item.trimmed();
    if (item.isEmpty()) continue;
    // An entry without a parameter of this name, else the entry whose pattern it fits best
    // (the longest fixed text; its parameter with as many colons as the entry's takes).
    int best = -1;
    qsizetype best_fixed = -1;
    for (int i = 0; i < static_cast<int>(rows_.size()); ++i) {
      const Row& r = rows_[i];
      if (std::find(order_.begin(), order_.end(), i) != order_.end()) continue;
      const Entry& e = r.entry;
      if (!r.param) {
        if (item == e.before) {
          best = i;
          break;
        }
        continue;
      }
      if (!item.startsWith(e.before) || !item.endsWith(e.after) ||
          item.size() <= e.before.size() + e.after.size()) {
        continue;
      }
      const QString param = item.mid(e.before.size(), item.size() - e.before.size() - e.after.size());
      const auto [least, most] = colonRange(e.param);
      const int colons = static_cast<int>(param.count(':'));
      if (colons < least || colons > most) continue;
      const qsizetype fixed = e.before.size() + e.after.size();
      if (fixed > best_fixed) {
        best = i;
        best_fixed = fixed;
      }
    }
    if (best < 0 || (exclusive_ && !order_.empty())) {
      others << item;
      continue;
    }
    Row& r = rows_[best];
    if (r.param) r.param->setText(item.mid(r.entry.before.size(), item.size() - r.entry.before.size() - r.entry.after.size()));
    r.box->setChecked(true);
    order_.push_back(best);
  }
  other_->setText(others.join(","));
  setting_ = false;
  update();
}

QCheckBox* PickList::checkBox(const QString& label) const {
  for (const Row& r : rows_) {
    if (r.entry.label() == label) return r.box;
  }
  return nullptr;
}

QLineEdit* PickList::parameterField(const QString& label) const {
  for (const Row& r : rows_) {
    if (r.entry.label() == label) return r.param;
  }
  return nullptr;
}

void PickList::setProblem(const QString& text) {
  // Beside the list, cut to a short line (the whole of it in the tooltip).
  problem_text_ = text;
  problem_->setText(problem_->fontMetrics().elidedText(text, Qt::ElideRight, kProblemWidth));
  problem_->setToolTip(text);
  problem_->setVisible(!text.isEmpty());
}

QString PickList::problem() const { return problem_text_; }

void PickList::update() {
  if (setting_) return;
  const QString text = chosen().join(", ");
  summary_->setText(text);
  summary_->setToolTip(text.isEmpty() ? tr("Nothing chosen: open the list to choose") : text);
  summary_->setCursorPosition(0);
  setProblem({});
  emit changed();
}

}  // namespace needlelab::ui
