#pragma once

#include <QWidget>
#include <functional>
#include <map>
#include <optional>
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
  std::string path;  ///< As validation names it: "needle.length_mm", "tissue_model.lambda_min".
};
[[nodiscard]] const std::vector<PhantomField>& phantomFields();

/// The tissue layers and the needle, template, bevel and tissue-model parameters as two
/// tables. An edited cell is validated like a phantom file and applied as an undoable edit;
/// a refused one shows the values in force again and says why next to its table, in words
/// ("prostate: μ must be ≤ 1e7 Pa (got 2e7 Pa)"), the cell marked. One such message per
/// cell: it goes when the cell's next edit is taken, when what was typed would be taken now
/// (another field changed), or on undo, redo and another document.
class PhantomEditor : public QWidget {
  Q_OBJECT

 public:
  explicit PhantomEditor(Document* doc, QWidget* parent = nullptr);
  /// Ends the layer table's frozen name column before the table goes: the table's model
  /// signals and events while it is destroyed must not reach it (UBSan saw the call).
  ~PhantomEditor() override;
  [[nodiscard]] QTableWidget* layerTable() const { return layers_; }
  [[nodiscard]] QTableWidget* parameterTable() const { return params_; }
  /// Accepted values that make no physical sense (sceneWarnings), under the layers; empty
  /// and hidden when there are none.
  [[nodiscard]] QString warningText() const;
  /// The refused edits of the layer table, one line each, under it; empty and hidden when
  /// there are none.
  [[nodiscard]] QString layerRefusalText() const;
  /// The same for the needle, template, bevel and tissue-model table, under it.
  [[nodiscard]] QString parameterRefusalText() const;

 signals:
  void message(const QString& text);

 private:
  /// A cell of the layer table (`layer`) or of the parameter table (column 0).
  struct Cell {
    bool layer;
    int row, col;
    auto operator<=>(const Cell&) const = default;
  };
  /// A refused edit of a cell: what was typed there and why it was refused, in words.
  struct Refusal {
    QString typed;
    QString why;
  };
  void refresh();
  void cellEdited(Cell cell);
  /// `phantom` with `text` in the cell; nullopt and `why` (in words) when it is not a number.
  [[nodiscard]] std::optional<Phantom> withText(const Phantom& phantom, Cell cell, const QString& text,
                                                QString* why) const;
  /// Keeps the refusals that what was typed would still meet now, in today's words.
  void judgeRefusals();
  void showRefusals();

  Document* doc_;
  QTableWidget* layers_ = nullptr;
  QObject* frozen_names_ = nullptr;  ///< The layer table's frozen name column (its helper).
  QTableWidget* params_ = nullptr;
  QLabel* warnings_ = nullptr;
  QLabel* layer_refusals_ = nullptr;
  QLabel* parameter_refusals_ = nullptr;
  std::map<Cell, Refusal> refusals_;
  bool said_refusal_ = false;  // the last message sent to the status bar was a refusal
};

}  // namespace needlelab::ui
