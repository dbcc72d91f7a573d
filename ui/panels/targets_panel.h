#pragma once

#include <QWidget>
#include <map>

class QTableWidget;

namespace needlelab::ui {

class Document;

/// The targets of the plan: one row each (id, name, depth, lateral position, planned entry
/// offset and the nearest template hole). Select a row to steer to it, edit the name cell to
/// rename, Delete target removes it; every change is an undoable edit of the document.
class TargetsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TargetsPanel(Document* doc, QWidget* parent = nullptr);

  /// Planned entry offsets y_entry per target id (from the simulation thread).
  void setEntryOffsets(const std::map<int, double>& offsets_mm);
  /// Template hole pitch for "nearest hole".
  static constexpr double kHolePitchMm = 5.0;

  [[nodiscard]] QTableWidget* table() const { return table_; }
  /// Renames a target (the whole text becomes its name); false with a message if refused.
  bool renameTarget(int id, const QString& name);
  bool deleteTarget(int id);

 signals:
  void message(const QString& text);

 private:
  void refresh();

  Document* doc_;
  QTableWidget* table_ = nullptr;
  std::map<int, double> offsets_;
};

}  // namespace needlelab::ui
