#pragma once

#include <QHeaderView>
#include <QTableWidget>

namespace needlelab::ui {

/// Refills a table whose columns fit their contents in one pass: while it lives the header
/// does not re-measure (with ResizeToContents every setItem re-measures every row, so filling
/// N rows is quadratic: 200 targets took 8 s), and on destruction the columns are fitted once
/// (Qt measures at most resizeContentsPrecision() rows, 1000 by default). The header's mode
/// is taken from its first section and given back to all (the tables here use one mode).
/// Signals of the table are blocked meanwhile, as a refill is not an edit.
class TableRefill {
 public:
  explicit TableRefill(QTableWidget* table)
      : table_(table), blocked_(table->blockSignals(true)), mode_(table->horizontalHeader()->sectionResizeMode(0)) {
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  }
  ~TableRefill() {
    table_->horizontalHeader()->setSectionResizeMode(mode_);
    if (mode_ != QHeaderView::ResizeToContents) table_->resizeColumnsToContents();
    table_->blockSignals(blocked_);
  }
  TableRefill(const TableRefill&) = delete;
  TableRefill& operator=(const TableRefill&) = delete;

 private:
  QTableWidget* table_;
  bool blocked_;
  QHeaderView::ResizeMode mode_;
};

}  // namespace needlelab::ui
