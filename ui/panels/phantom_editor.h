#pragma once

#include <QWidget>
#include <span>

#include "phantom/phantom.h"

class QTableWidget;

namespace needlelab::ui {

class Document;

/// One editable number of the phantom: its label and unit for people, what it does, and how
/// to read and write it. The editor's rows are this table; a new parameter is one row.
struct PhantomField {
  const char* label;
  const char* unit;  ///< "" when dimensionless; "0/1" for a switch.
  const char* help;
  double (*get)(const Scene&);
  void (*set)(Scene&, double);
};
[[nodiscard]] std::span<const PhantomField> phantomFields();
/// The columns of the layer table, likewise.
struct LayerField {
  const char* label;
  const char* unit;
  const char* help;
  double (*get)(const Layer&);
  void (*set)(Layer&, double);
};
[[nodiscard]] std::span<const LayerField> layerFields();

/// The tissue layers and the needle, template, bevel and tissue-model parameters as two
/// tables. An edited cell is validated like a phantom file and applied as an undoable edit;
/// a refused one shows the values in force again and says why.
class PhantomEditor : public QWidget {
  Q_OBJECT

 public:
  explicit PhantomEditor(Document* doc, QWidget* parent = nullptr);
  [[nodiscard]] QTableWidget* layerTable() const { return layers_; }
  [[nodiscard]] QTableWidget* parameterTable() const { return params_; }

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
};

}  // namespace needlelab::ui
