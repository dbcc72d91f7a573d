#include "panels/targets_panel.h"

#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "document.h"
#include "panels/table_refill.h"

namespace needlelab::ui {

namespace {
enum Column { kId, kName, kDepth, kLateral, kEntry, kHole, kColumns };
}  // namespace

TargetsPanel::TargetsPanel(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(0, kColumns);
  table_->setHorizontalHeaderLabels(
      {"#", "Name", "x [mm]", "y [mm]", "entry [mm]", "hole [mm]"});
  table_->horizontalHeaderItem(kName)->setToolTip("The target's name (double-click to rename)");
  table_->horizontalHeaderItem(kEntry)->setToolTip(
      "Planned entry offset: where base and template start so that a straight insertion reaches "
      "the target");
  table_->horizontalHeaderItem(kHole)->setToolTip("Nearest template hole (5 mm pitch) to the entry");
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setVisible(false);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  table_->setToolTip("Click the slice to add a target, drag it to move; double-click a name to rename");
  layout->addWidget(table_);
  auto* del = new QPushButton("Delete target");
  del->setToolTip("Remove the selected target (undo with Ctrl+Z)");
  layout->addWidget(del);

  connect(del, &QPushButton::clicked, this, [this] { deleteTarget(doc_->selectedTarget()); });
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) {
    if (row < 0 || !table_->item(row, kId)) return;
    doc_->selectTarget(table_->item(row, kId)->data(Qt::UserRole).toInt());
  });
  connect(table_, &QTableWidget::cellChanged, this, [this](int row, int col) {
    if (col != kName || !table_->item(row, kId)) return;
    renameTarget(table_->item(row, kId)->data(Qt::UserRole).toInt(), table_->item(row, kName)->text());
  });
  connect(doc_, &Document::phantomChanged, this, &TargetsPanel::refresh);
  connect(doc_, &Document::selectionChanged, this, &TargetsPanel::refresh);
  refresh();
}

void TargetsPanel::setEntryOffsets(const std::map<int, double>& offsets_mm) {
  offsets_ = offsets_mm;
  refresh();
}

bool TargetsPanel::renameTarget(int id, const QString& name) {
  Phantom p = doc_->phantom();
  bool found = false;
  for (Target& t : p.targets) {
    if (t.id != id) continue;
    if (t.name == name.toStdString()) return true;
    t.name = name.toStdString();
    found = true;
  }
  if (!found) return false;
  QString error;
  const bool ok = doc_->editPhantom(p, QString("rename target %1").arg(id), Document::kKeepSelection, &error);
  if (!ok) emit message(error);
  return ok;
}

bool TargetsPanel::deleteTarget(int id) {
  Phantom p = doc_->phantom();
  const auto it = std::find_if(p.targets.begin(), p.targets.end(), [id](const Target& t) { return t.id == id; });
  if (it == p.targets.end()) {
    emit message("no target selected");
    return false;
  }
  p.targets.erase(it);
  QString error;
  const bool ok = doc_->editPhantom(p, QString("delete target %1").arg(id), Document::kKeepSelection, &error);
  emit message(ok ? QString("deleted target %1").arg(id) : error);
  return ok;
}

void TargetsPanel::refresh() {
  const TableRefill refill(table_);
  const std::vector<Target>& targets = doc_->phantom().targets;
  table_->setRowCount(static_cast<int>(targets.size()));
  auto cell = [](const QString& text, bool editable = false) {
    auto* item = new QTableWidgetItem(text);
    if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    return item;
  };
  int selected_row = -1;
  for (int r = 0; r < static_cast<int>(targets.size()); ++r) {
    const Target& t = targets[r];
    QTableWidgetItem* id = cell(QString::number(t.id));
    id->setData(Qt::UserRole, t.id);
    table_->setItem(r, kId, id);
    table_->setItem(r, kName, cell(QString::fromStdString(t.name), true));
    table_->setItem(r, kDepth, cell(QString::number(t.depth_mm, 'f', 2)));
    table_->setItem(r, kLateral, cell(QString::number(t.y_mm, 'f', 2)));
    const auto entry = offsets_.find(t.id);
    if (entry != offsets_.end()) {
      const double hole = std::round(entry->second / kHolePitchMm) * kHolePitchMm;
      table_->setItem(r, kEntry, cell(QString::number(entry->second, 'f', 2)));
      table_->setItem(r, kHole, cell(QString::number(hole, 'f', 0)));
    } else {
      table_->setItem(r, kEntry, cell("–"));
      table_->setItem(r, kHole, cell("–"));
    }
    if (t.id == doc_->selectedTarget()) selected_row = r;
  }
  if (selected_row >= 0) table_->selectRow(selected_row);
}

}  // namespace needlelab::ui
