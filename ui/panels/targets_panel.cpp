#include "panels/targets_panel.h"

#include <QAction>
#include <QKeySequence>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QApplication>
#include <QLabel>
#include <QLocale>
#include <QStyle>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "core_words.h"
#include "document.h"
#include "panels/table_refill.h"

namespace needlelab::ui {

namespace {
enum Column { kId, kName, kDepth, kLateral, kEntry, kHole, kStraightError, kWarnings, kColumns };
}  // namespace

TargetsPanel::TargetsPanel(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(0, kColumns);
  table_->setHorizontalHeaderLabels(
      {"#", tr("Name"), tr("x [mm]"), tr("y [mm]"), tr("entry [mm]"), tr("hole"), tr("straight error [mm]"),
       tr("warnings")});
  table_->horizontalHeaderItem(kName)->setToolTip(tr("The target's name (double-click to rename)"));
  table_->horizontalHeaderItem(kEntry)->setToolTip(tr("Planned entry offset: where base and template start (free entry: so that a straight "
      "insertion reaches the target; through a hole: the centre of the hole nearest to that)"));
  table_->horizontalHeaderItem(kHole)->setToolTip(tr("The template hole the planned entry uses, as on the device: rows by their offset from the "
      "reference row (template.hole_pitch_mm apart), and the offset from the hole's centre when "
      "the entry falls between holes"));
  table_->horizontalHeaderItem(kStraightError)
      ->setToolTip(tr("How far the straight insertion from the entry passes from the target at its depth (y of "
          "the "
          "target minus y of that insertion's tip): 0 for a free entry; through a hole, what "
          "steering "
          "must correct (at most half a pitch)"));
  table_->horizontalHeaderItem(kWarnings)->setToolTip(tr("The planned path within the margin of an organ at risk, or the target outside the biopsy organ"));
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setVisible(false);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  table_->setToolTip(tr("Click the slice to add a target, drag it to move; double-click a name to rename"));
  layout->addWidget(table_);
  warnings_ = new QLabel;
  warnings_->setObjectName("target_warnings");
  warnings_->setWordWrap(true);
  warnings_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  warnings_->setStyleSheet("QLabel { color: #b43c00; }");
  warnings_->setVisible(false);
  layout->addWidget(warnings_);
  auto* entry_row = new QHBoxLayout;
  auto* entry_label = new QLabel(tr("Entry"));
  entry_ = new QComboBox;
  entry_->setObjectName("entry");
  entry_->addItem(tr("free"), static_cast<int>(EntryMode::kFree));
  entry_->addItem(tr("through the nearest hole"), static_cast<int>(EntryMode::kHole));
  entry_->setToolTip(tr("Free: base and template start at the offset that makes a straight insertion hit the target. "
      "Through the nearest hole: at the centre of the template hole nearest to it (the phantom's "
      "planning.entry); steering corrects the rest"));
  entry_label->setBuddy(entry_);
  entry_row->addWidget(entry_label);
  entry_row->addWidget(entry_, 1);
  layout->addLayout(entry_row);
  auto* margin_row = new QHBoxLayout;
  auto* margin_label = new QLabel(tr("Organ-at-risk margin"));
  margin_ = new QDoubleSpinBox;
  margin_->setObjectName("organ_margin");
  margin_->setRange(0.0, 20.0);
  margin_->setDecimals(1);
  margin_->setSingleStep(0.5);
  margin_->setSuffix(" mm");
  margin_->setToolTip(tr("Warn when a planned path or the needle passes this close to an organ marked at_risk"));
  margin_label->setBuddy(margin_);
  margin_row->addWidget(margin_label);
  margin_row->addWidget(margin_, 1);
  layout->addLayout(margin_row);
  auto* del = new QPushButton(tr("Delete target"));
  del->setToolTip(tr("Remove the selected target (undo with Ctrl+Z)"));
  layout->addWidget(del);

  connect(del, &QPushButton::clicked, this, [this] { deleteTarget(doc_->selectedTarget()); });
  // Delete from the table too: its Delete key and its context menu (the Edit menu has one).
  auto* delete_action = new QAction(tr("Delete target"), table_);
  delete_action->setObjectName("delete_target_in_table");
  delete_action->setShortcut(QKeySequence::Delete);
  delete_action->setShortcutContext(Qt::WidgetShortcut);  // not while a name is being edited
  connect(delete_action, &QAction::triggered, this, [this] { deleteTarget(doc_->selectedTarget()); });
  table_->addAction(delete_action);
  table_->setContextMenuPolicy(Qt::ActionsContextMenu);
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) {
    if (row < 0 || !table_->item(row, kId)) return;
    doc_->selectTarget(table_->item(row, kId)->data(Qt::UserRole).toInt());
  });
  connect(table_, &QTableWidget::cellChanged, this, [this](int row, int col) {
    if (col != kName || !table_->item(row, kId)) return;
    renameTarget(table_->item(row, kId)->data(Qt::UserRole).toInt(), table_->item(row, kName)->text());
  });
  connect(entry_, &QComboBox::currentIndexChanged, this,
          [this](int index) { setEntry(static_cast<EntryMode>(entry_->itemData(index).toInt())); });
  connect(margin_, &QDoubleSpinBox::valueChanged, this, [this](double v) { emit organMarginChanged(v); });
  connect(doc_, &Document::phantomChanged, this, &TargetsPanel::refresh);
  connect(doc_, &Document::selectionChanged, this, &TargetsPanel::refresh);
  refresh();
}

void TargetsPanel::setTargetChecks(const std::map<int, TargetCheck>& checks) {
  checks_ = checks;
  refresh();
}

void TargetsPanel::setOrganMargin(double margin_mm) {
  const QSignalBlocker block(margin_);
  margin_->setValue(margin_mm);
}

bool TargetsPanel::renameTarget(int id, const QString& name) {
  QString error;
  const bool ok = doc_->renameTarget(id, name, &error);
  if (!ok && !error.isEmpty()) emit message(error);
  return ok;
}

bool TargetsPanel::setEntry(EntryMode entry) {
  Phantom p = doc_->phantom();
  if (p.planning.entry == entry) return true;
  p.planning.entry = entry;
  QString error;
  const QString what = entry == EntryMode::kHole ? tr("entry through the nearest hole") : tr("free entry");
  const bool ok = doc_->editPhantom(p, what, Document::kKeepSelection, &error);
  if (!ok) {
    emit message(error);
    refresh();  // the choice in force shown again
  }
  return ok;
}

bool TargetsPanel::deleteTarget(int id) {
  QString said;
  const bool ok = doc_->deleteTarget(id, &said);
  emit message(said);
  return ok;
}

void TargetsPanel::refresh() {
  {
    const QSignalBlocker block(entry_);
    entry_->setCurrentIndex(entry_->findData(static_cast<int>(doc_->phantom().planning.entry)));
  }
  const TableRefill refill(table_);
  const std::vector<Target>& targets = doc_->phantom().targets;
  table_->setRowCount(static_cast<int>(targets.size()));
  auto cell = [](const QString& text, bool editable = false) {
    auto* item = new QTableWidgetItem(text);
    if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    return item;
  };
  const QLocale shown;  // numbers as the window's locale writes them
  int selected_row = -1;
  QStringList selected_warnings;
  for (int r = 0; r < static_cast<int>(targets.size()); ++r) {
    const Target& t = targets[r];
    QTableWidgetItem* id = cell(QString::number(t.id));
    id->setData(Qt::UserRole, t.id);
    table_->setItem(r, kId, id);
    table_->setItem(r, kName, cell(QString::fromStdString(t.name), true));
    table_->setItem(r, kDepth, cell(shown.toString(t.depth_mm, 'f', 2)));
    table_->setItem(r, kLateral, cell(shown.toString(t.y_mm, 'f', 2)));
    const auto check = checks_.find(t.id);
    if (check != checks_.end()) {
      const TargetCheck& c = check->second;
      table_->setItem(r, kEntry, cell(shown.toString(c.y_entry_mm, 'f', 2)));
      table_->setItem(r, kHole, cell(QString::fromStdString(templateHoleName(c.hole))));
      table_->setItem(r, kStraightError, cell(shown.toString(c.straight_error_mm, 'f', 2)));
      QStringList warnings;
      for (const TargetWarning& w : c.warnings) warnings << QString::fromStdString(warningText(w, windowWords()));
      QTableWidgetItem* w = cell(warnings.isEmpty() ? QString("–") : "\u26a0 " + warnings.join("; "));
      if (!warnings.isEmpty()) {
        w->setForeground(QColor(180, 60, 0));
        w->setToolTip(warnings.join("\n"));
        // Marked where the eye is too: the warnings column is off to the right in a narrow dock.
        id->setIcon(QApplication::style()->standardIcon(QStyle::SP_MessageBoxWarning));
        id->setToolTip(warnings.join("\n"));
      }
      if (t.id == doc_->selectedTarget()) selected_warnings = warnings;
      table_->setItem(r, kWarnings, w);
    } else {
      table_->setItem(r, kEntry, cell("–"));
      table_->setItem(r, kHole, cell("–"));
      table_->setItem(r, kStraightError, cell("–"));
      table_->setItem(r, kWarnings, cell("–"));
    }
    if (t.id == doc_->selectedTarget()) selected_row = r;
  }
  if (selected_row >= 0) table_->selectRow(selected_row);
  warnings_->setText(selected_warnings.isEmpty()
                         ? QString()
                         : tr("\u26a0 Target %1: %2").arg(doc_->selectedTarget()).arg(selected_warnings.join("; ")));
  warnings_->setVisible(!selected_warnings.isEmpty());
}

}  // namespace needlelab::ui
