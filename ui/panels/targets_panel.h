#pragma once

#include <QWidget>
#include <map>

#include "control/plan.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace needlelab::ui {

class Document;

/// The targets of the plan: one row each (id, name, depth, lateral position, planned entry
/// offset, the template hole it uses, the straight-insertion error from that entry, warnings
/// near organs at risk) and the entry's choice (free or through the nearest template hole,
/// the phantom's planning.entry). Select a row to steer to it, edit the name cell to
/// rename, Delete target removes it; every change is an undoable edit of the document.
class TargetsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TargetsPanel(Document* doc, QWidget* parent = nullptr);

  /// Planned entry, template hole and warnings per target id (from the simulation thread).
  void setTargetChecks(const std::map<int, TargetCheck>& checks);
  /// The margin around organs at risk shown in its box (the window owns the setting).
  void setOrganMargin(double margin_mm);
  [[nodiscard]] QDoubleSpinBox* organMarginBox() const { return margin_; }
  /// "Entry: free / through the nearest hole".
  [[nodiscard]] QComboBox* entryBox() const { return entry_; }

  [[nodiscard]] QTableWidget* table() const { return table_; }
  /// Renames a target (the whole text becomes its name); false with a message if refused.
  bool renameTarget(int id, const QString& name);
  bool deleteTarget(int id);
  /// Sets the phantom's planning.entry (an undoable edit); false with a message if refused.
  bool setEntry(EntryMode entry);

 signals:
  void message(const QString& text);
  /// The user changed the margin around organs at risk (mm).
  void organMarginChanged(double margin_mm);

 private:
  void refresh();

  Document* doc_;
  QTableWidget* table_ = nullptr;
  /// The selected target's warnings in full, under the table (its column is off to the right).
  QLabel* warnings_ = nullptr;
  std::map<int, TargetCheck> checks_;
  QDoubleSpinBox* margin_ = nullptr;
  QComboBox* entry_ = nullptr;
};

}  // namespace needlelab::ui
