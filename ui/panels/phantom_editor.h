#pragma once

#include <QWidget>
#include <functional>
#include <vector>

#include "phantom/phantom.h"

class QLabel;
class QTableWidget;

namespace needlelab::ui {

class Document;

/// One editable number of the needle, template, bevel and tissue model: a row of their field
/// tables (sim/scene_fields.h), read and written as a number. The editor's rows are these; a
/// new field of those records is a new row of its table. The layer table's columns are
/// layerFields() likewise.
struct PhantomField {
  const char* key;
  const char* label;
  const char* unit;  ///< "" when dimensionless; "0/1" for a switch.
  const char* help;
  std::function<double(const Scene&)> get;
  std::function<void(Scene&, double)> set;
};
[[nodiscard]] const std::vector<PhantomField>& phantomFields();

/// The tissue layers and the needle, template, bevel and tissue-model parameters as two
/// tables. An edited cell is validated like a phantom file and applied as an undoable edit;
/// a refused one shows the values in force again and says why.
class PhantomEditor : public QWidget {
  Q_OBJECT

 public:
  explicit PhantomEditor(Document* doc, QWidget* parent = nullptr);
  [[nodiscard]] QTableWidget* layerTable() const { return layers_; }
  [[nodiscard]] QTableWidget* parameterTable() const { return params_; }
  /// Accepted values that make no physical sense (sceneWarnings), under the layers; empty
  /// and hidden when there are none.
  [[nodiscard]] QString warningText() const;

 signals:
  void message(const QString& text);

 private:
  void refresh();
  void layerEdited(int row, int col);
  void parameterEdited(int row);
  void commit(const Phantom& edited, const QString& what);

  Document* doc_;
  QTableWidget* layers_ = nullptr;
  QTableWidget* params_ = nullptr;
  QLabel* warnings_ = nullptr;
};

}  // namespace needlelab::ui
