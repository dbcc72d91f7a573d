#include "panels/phantom_editor.h"

#include <QHeaderView>
#include <QColor>
#include <QEvent>
#include <QLabel>
#include <QScrollBar>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <type_traits>
#include <variant>

#include "core_words.h"
#include "document.h"
#include "field_words.h"
#include "panels/table_refill.h"
#include "phantom/scene_diff.h"
#include "sim/scene_fields.h"

namespace needlelab::ui {

namespace {

template <class R>
void addRows(std::vector<PhantomField>& rows, std::span<const RecordField<R>> fields,
             R Scene::*record, const char* path) {
  for (const RecordField<R>& f : fields) {
    std::visit(
        [&](auto m) {
          using V = std::remove_cvref_t<decltype(R{}.*m)>;
          if constexpr (std::is_arithmetic_v<V>) {
            rows.push_back({f.key, f.label, std::is_same_v<V, bool> ? "0/1" : f.unit, f.help,
                            [record, m](const Scene& s) { return static_cast<double>((s.*record).*m); },
                            [record, m](Scene& s, double v) {
                              if constexpr (std::is_same_v<V, bool>) {
                                (s.*record).*m = v != 0.0;
                              } else {
                                (s.*record).*m = static_cast<V>(v);
                              }
                            },
                            std::string(path) + f.key});
          }
        },
        f.member);
  }
}

/// The text of a layer's field in its cell.
QString cellText(const Layer& l, const RecordField<Layer>& f) {
  return std::visit(
      [&](auto m) {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(l.*m)>, std::string>) {
          return QString::fromStdString(l.*m);
        } else {
          return editableNumber(static_cast<double>(l.*m));
        }
      },
      f.member);
}

/// "needle length [mm]", in the window's language.
QString withUnit(const char* label, const char* unit) {
  return *unit ? QString("%1 [%2]").arg(coreWord(label), coreWord(unit)) : coreWord(label);
}

/// A label that says what was refused or is amiss, under a table: word-wrapped, in `colour`.
QLabel* noteLabel(const char* name, const char* colour) {
  auto* label = new QLabel;
  label->setObjectName(name);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  label->setStyleSheet(QString("QLabel { color: %1; }").arg(colour));
  label->setVisible(false);
  return label;
}

/// Keeps `table`'s first column in view when it scrolls sideways: a view of the same model
/// showing only that column, laid over the table's left edge and scrolled with it (Qt's
/// frozen-column pattern). It edits and selects the same cells.
class FrozenFirstColumn : public QObject {
 public:
  explicit FrozenFirstColumn(QTableView* table) : QObject(table), table_(table), frozen_(new QTableView(table)) {
    frozen_->setObjectName("layer_names_frozen");
    frozen_->setModel(table->model());
    frozen_->setSelectionModel(table->selectionModel());
    frozen_->setFocusPolicy(Qt::NoFocus);
    frozen_->verticalHeader()->hide();
    frozen_->verticalHeader()->setMinimumSectionSize(table->verticalHeader()->minimumSectionSize());
    frozen_->verticalHeader()->setDefaultSectionSize(table->verticalHeader()->defaultSectionSize());
    frozen_->horizontalHeader()->setSectionResizeMode(QHeaderView::Fixed);
    frozen_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    frozen_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    frozen_->setVerticalScrollMode(table->verticalScrollMode());
    frozen_->setEditTriggers(table->editTriggers());
    frozen_->setStyleSheet("QTableView { border: none; border-right: 1px solid palette(mid); }");
    table->setHorizontalScrollMode(QAbstractItemView::ScrollPerPixel);
    table->viewport()->stackUnder(frozen_);
    connect(table->horizontalHeader(), &QHeaderView::sectionResized, this, [this](int section, int, int size) {
      if (section == 0) frozen_->setColumnWidth(0, size);
      place();
    });
    connect(table->verticalHeader(), &QHeaderView::sectionResized, this,
            [this](int section, int, int size) { frozen_->setRowHeight(section, size); });
    connect(table->model(), &QAbstractItemModel::columnsInserted, this, [this] { hideOthers(); });
    connect(table->model(), &QAbstractItemModel::modelReset, this, [this] { hideOthers(); });
    connect(frozen_->verticalScrollBar(), &QAbstractSlider::valueChanged, table->verticalScrollBar(),
            &QAbstractSlider::setValue);
    connect(table->verticalScrollBar(), &QAbstractSlider::valueChanged, frozen_->verticalScrollBar(),
            &QAbstractSlider::setValue);
    table->installEventFilter(this);
    hideOthers();
    place();
    frozen_->show();
  }

  bool eventFilter(QObject* watched, QEvent* event) override {
    if (watched == table_ && (event->type() == QEvent::Resize || event->type() == QEvent::LayoutRequest)) place();
    return false;
  }

 private:
  void hideOthers() {
    for (int c = 1; c < table_->model()->columnCount(); ++c) frozen_->setColumnHidden(c, true);
    frozen_->setColumnWidth(0, table_->columnWidth(0));
  }
  void place() {
    const int left = table_->verticalHeader()->isVisible() ? table_->verticalHeader()->width() : 0;
    frozen_->setGeometry(table_->frameWidth() + left, table_->frameWidth(), table_->columnWidth(0),
                         table_->viewport()->height() + table_->horizontalHeader()->height());
  }

  QTableView* table_;
  QTableView* frozen_;
};

/// The background of a cell whose edit was refused (the scene warnings' is amber).
const QColor kRefusedCell(255, 205, 205);

}  // namespace

const std::vector<PhantomField>& phantomFields() {
  static const std::vector<PhantomField> rows = [] {
    std::vector<PhantomField> r;
    addRows(r, needleFields(), &Scene::needle, "needle.");
    addRows(r, templateFields(), &Scene::needle_template, "template.");
    addRows(r, bevelFields(), &Scene::bevel, "bevel.");
    addRows(r, tissueModelFields(), &Scene::tissue, "tissue_model.");
    return r;
  }();
  return rows;
}

PhantomEditor::PhantomEditor(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* layout = new QVBoxLayout(this);
  const auto columns = layerFields();
  layers_ = new QTableWidget(0, static_cast<int>(columns.size()));
  QStringList headers;
  for (const RecordField<Layer>& f : columns) headers << withUnit(f.label, f.unit);
  layers_->setHorizontalHeaderLabels(headers);
  for (int c = 0; c < static_cast<int>(columns.size()); ++c) {
    layers_->horizontalHeaderItem(c)->setToolTip(coreWord(columns[c].help));
  }
  layers_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layers_->verticalHeader()->setVisible(false);
  // Compact rows, so that a typical phantom's layers (five, six) show without scrolling.
  layers_->verticalHeader()->setDefaultSectionSize(
      std::max(layers_->verticalHeader()->minimumSectionSize(), layers_->fontMetrics().height() + 8));
  // The layers' names stay in view when the table scrolls sideways in a narrow dock.
  frozen_names_ = new FrozenFirstColumn(layers_);
  layout->addWidget(new QLabel(tr("Tissue layers")));
  layout->addWidget(layers_);
  // Under the table: its refused edits, then the accepted values that make no sense.
  layer_refusals_ = noteLabel("layer_refusals", "#b00020");
  layout->addWidget(layer_refusals_);
  warnings_ = noteLabel("phantom_warnings", "#a05a00");
  layout->addWidget(warnings_);

  const std::vector<PhantomField>& fields = phantomFields();
  params_ = new QTableWidget(static_cast<int>(fields.size()), 1);
  params_->setHorizontalHeaderLabels({tr("value")});
  params_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  // The values stay visible in a narrow dock: long names are cut, and in full in tooltips.
  params_->horizontalHeader()->setMinimumSectionSize(80);
  params_->verticalHeader()->setMaximumWidth(190);
  QStringList rows;
  for (const PhantomField& f : fields) rows << withUnit(f.label, f.unit);
  params_->setVerticalHeaderLabels(rows);
  for (int r = 0; r < static_cast<int>(fields.size()); ++r) {
    params_->verticalHeaderItem(r)->setToolTip(coreWord(fields[r].help));
  }
  layout->addWidget(new QLabel(tr("Needle, template, bevel and tissue model")));
  layout->addWidget(params_);
  parameter_refusals_ = noteLabel("parameter_refusals", "#b00020");
  layout->addWidget(parameter_refusals_);

  connect(layers_, &QTableWidget::cellChanged, this, [this](int row, int col) { cellEdited({true, row, col}); });
  connect(params_, &QTableWidget::cellChanged, this, [this](int row, int) { cellEdited({false, row, 0}); });
  connect(doc_, &Document::phantomChanged, this, &PhantomEditor::refresh);
  // Undo, redo, another document: what was refused before is history.
  connect(doc_, &Document::historyMoved, this, [this] {
    refusals_.clear();
    refresh();
  });
  refresh();
}

PhantomEditor::~PhantomEditor() { delete frozen_names_; }

void PhantomEditor::refresh() {
  judgeRefusals();
  {
    const TableRefill refill(layers_);
    const std::vector<Layer>& layers = doc_->phantom().scene.tissue.layers;
    layers_->setRowCount(static_cast<int>(layers.size()));
    // Tall enough for up to six rows (more scroll), whatever height the dock gives the tables.
    const int shown = std::clamp(static_cast<int>(layers.size()), 1, 6);
    layers_->setMinimumHeight(2 * layers_->frameWidth() + layers_->horizontalHeader()->sizeHint().height() +
                              shown * layers_->verticalHeader()->defaultSectionSize() +
                              layers_->horizontalScrollBar()->sizeHint().height());
    for (int r = 0; r < static_cast<int>(layers.size()); ++r) {
      const auto columns = layerFields();
      for (int c = 0; c < static_cast<int>(columns.size()); ++c) {
        layers_->setItem(r, c, new QTableWidgetItem(cellText(layers[r], columns[c])));
      }
    }
  }
  // Accepted values that make no sense: said under the table until fixed, the cells marked.
  QStringList warned;
  for (const std::string& w : sceneWarnings(doc_->phantom().scene)) warned << "⚠ " + QString::fromStdString(w);
  warnings_->setText(warned.join("\n"));
  warnings_->setVisible(!warned.isEmpty());
  {
    const QSignalBlocker block_layers(layers_);
    const auto columns = layerFields();
    const std::vector<Layer>& layers = doc_->phantom().scene.tissue.layers;
    for (int r = 0; r < static_cast<int>(layers.size()); ++r) {
      for (int c = 0; c < static_cast<int>(columns.size()); ++c) {
        if (std::holds_alternative<double Layer::*>(columns[c].member) &&
            std::get<double Layer::*>(columns[c].member) == &Layer::mu_pa && layers[r].mu_pa == 0.0) {
          layers_->item(r, c)->setBackground(QColor(255, 228, 190));
          layers_->item(r, c)->setToolTip(tr("μ = 0 Pa: this layer carries no load"));
        }
      }
    }
  }
  {
    const QSignalBlocker block(params_);
    const std::vector<PhantomField>& fields = phantomFields();
    for (int r = 0; r < static_cast<int>(fields.size()); ++r) {
      params_->setItem(r, 0, new QTableWidgetItem(editableNumber(fields[r].get(doc_->phantom().scene))));
    }
  }
  showRefusals();
}

std::optional<Phantom> PhantomEditor::withText(const Phantom& phantom, Cell cell, const QString& text,
                                               QString* why) const {
  Phantom p = phantom;
  if (!cell.layer) {
    const PhantomField& f = phantomFields()[cell.row];
    const std::optional<double> v = typedNumber(text);
    if (!v) {
      *why = notANumberInWords(f.path, text, &p);
      return std::nullopt;
    }
    f.set(p.scene, *v);
    return p;
  }
  Layer& l = p.scene.tissue.layers[cell.row];
  const RecordField<Layer>& f = layerFields()[cell.col];
  const bool parsed = std::visit(
      [&](auto m) {
        using V = std::remove_cvref_t<decltype(l.*m)>;
        if constexpr (std::is_same_v<V, std::string>) {
          l.*m = text.toStdString();
        } else {
          const std::optional<double> v = typedNumber(text);
          if (!v) return false;
          l.*m = static_cast<V>(*v);
        }
        return true;
      },
      f.member);
  if (!parsed) {
    *why = notANumberInWords("layers[" + std::to_string(cell.row) + "]." + f.key, text, &p);
    return std::nullopt;
  }
  return p;
}

void PhantomEditor::judgeRefusals() {
  const Phantom& now = doc_->phantom();
  for (auto it = refusals_.begin(); it != refusals_.end();) {
    const Cell cell = it->first;
    // A layer that is gone takes its refusals with it.
    if (cell.layer && cell.row >= static_cast<int>(now.scene.tissue.layers.size())) {
      it = refusals_.erase(it);
      continue;
    }
    QString why;
    const std::optional<Phantom> tried = withText(now, cell, it->second.typed, &why);
    const std::string problem = tried ? Document::phantomProblem(*tried) : std::string();
    if (tried && problem.empty()) {
      it = refusals_.erase(it);  // it would be taken now: the message no longer holds
      continue;
    }
    it->second.why = tried ? refusalInWords(problem, &*tried) : why;
    ++it;
  }
}

void PhantomEditor::showRefusals() {
  QStringList layer_lines, parameter_lines;
  const QSignalBlocker block_layers(layers_);
  const QSignalBlocker block_params(params_);
  for (const auto& [cell, refusal] : refusals_) {
    (cell.layer ? layer_lines : parameter_lines) << "✖ " + refusal.why;
    QTableWidgetItem* item = (cell.layer ? layers_ : params_)->item(cell.row, cell.col);
    if (!item) continue;
    item->setBackground(kRefusedCell);
    item->setToolTip(refusal.why);
  }
  layer_refusals_->setText(layer_lines.join("\n"));
  layer_refusals_->setVisible(!layer_lines.isEmpty());
  parameter_refusals_->setText(parameter_lines.join("\n"));
  parameter_refusals_->setVisible(!parameter_lines.isEmpty());
}

void PhantomEditor::cellEdited(Cell cell) {
  const QString text = (cell.layer ? layers_ : params_)->item(cell.row, cell.col)->text().trimmed();
  const Phantom& now = doc_->phantom();
  const QString what = cell.layer
                           ? tr("edit layer %1").arg(QString::fromStdString(now.scene.tissue.layers[cell.row].name))
                           : tr("edit %1").arg(coreWord(phantomFields()[cell.row].label));
  // The cell's earlier refusal goes with this edit; a taken edit refreshes without it.
  refusals_.erase(cell);
  QString why;
  const std::optional<Phantom> edited = withText(now, cell, text, &why);
  if (edited) {
    QString error;
    if (doc_->editPhantom(*edited, what, Document::kKeepSelection, &error)) {
      if (said_refusal_) emit message(QString());  // the status bar's refusal is history
      said_refusal_ = false;
      return;
    }
    why = refusalInWords(Document::phantomProblem(*edited), &*edited);
    emit message(error);
  } else {
    emit message(why);
  }
  said_refusal_ = true;
  refusals_[cell] = {text, why};
  refresh();  // the values in force, the refusal beside them
}

QString PhantomEditor::warningText() const { return warnings_->text(); }
QString PhantomEditor::layerRefusalText() const { return layer_refusals_->text(); }
QString PhantomEditor::parameterRefusalText() const { return parameter_refusals_->text(); }

}  // namespace needlelab::ui
