#include "panels/phantom_editor.h"

#include <QHeaderView>
#include <QColor>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include <type_traits>
#include <variant>

#include "document.h"
#include "io/numbers.h"
#include "panels/table_refill.h"
#include "phantom/scene_diff.h"
#include "sim/scene_fields.h"

namespace needlelab::ui {

namespace {

template <class R>
void addRows(std::vector<PhantomField>& rows, std::span<const RecordField<R>> fields,
             R Scene::*record) {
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
                            }});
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
          return QString::number(static_cast<double>(l.*m));
        }
      },
      f.member);
}

QString withUnit(const char* label, const char* unit) {
  return *unit ? QString("%1 [%2]").arg(label, unit) : QString(label);
}

}  // namespace

const std::vector<PhantomField>& phantomFields() {
  static const std::vector<PhantomField> rows = [] {
    std::vector<PhantomField> r;
    addRows(r, needleFields(), &Scene::needle);
    addRows(r, templateFields(), &Scene::needle_template);
    addRows(r, bevelFields(), &Scene::bevel);
    addRows(r, tissueModelFields(), &Scene::tissue);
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
    layers_->horizontalHeaderItem(c)->setToolTip(columns[c].help);
  }
  layers_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layers_->verticalHeader()->setVisible(false);
  layout->addWidget(new QLabel("Tissue layers"));
  layout->addWidget(layers_);
  warnings_ = new QLabel;
  warnings_->setObjectName("phantom_warnings");
  warnings_->setWordWrap(true);
  warnings_->setStyleSheet("QLabel { color: #a05a00; }");
  warnings_->setVisible(false);
  layout->addWidget(warnings_);

  const std::vector<PhantomField>& fields = phantomFields();
  params_ = new QTableWidget(static_cast<int>(fields.size()), 1);
  params_->setHorizontalHeaderLabels({"value"});
  params_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  // The values stay visible in a narrow dock: long names are cut, and in full in tooltips.
  params_->horizontalHeader()->setMinimumSectionSize(80);
  params_->verticalHeader()->setMaximumWidth(190);
  QStringList rows;
  for (const PhantomField& f : fields) rows << withUnit(f.label, f.unit);
  params_->setVerticalHeaderLabels(rows);
  for (int r = 0; r < static_cast<int>(fields.size()); ++r) {
    params_->verticalHeaderItem(r)->setToolTip(fields[r].help);
  }
  layout->addWidget(new QLabel("Needle, template, bevel and tissue model"));
  layout->addWidget(params_);

  connect(layers_, &QTableWidget::cellChanged, this, &PhantomEditor::layerEdited);
  connect(params_, &QTableWidget::cellChanged, this, [this](int row, int) { parameterEdited(row); });
  connect(doc_, &Document::phantomChanged, this, &PhantomEditor::refresh);
  refresh();
}

void PhantomEditor::refresh() {
  {
    const TableRefill refill(layers_);
    const std::vector<Layer>& layers = doc_->phantom().scene.tissue.layers;
    layers_->setRowCount(static_cast<int>(layers.size()));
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
          layers_->item(r, c)->setToolTip("μ = 0 Pa: this layer carries no load");
        }
      }
    }
  }
  const QSignalBlocker block(params_);
  const std::vector<PhantomField>& fields = phantomFields();
  for (int r = 0; r < static_cast<int>(fields.size()); ++r) {
    params_->setItem(r, 0, new QTableWidgetItem(QString::number(fields[r].get(doc_->phantom().scene))));
  }
}

void PhantomEditor::commit(const Phantom& edited, const QString& what) {
  QString error;
  if (!doc_->editPhantom(edited, what, Document::kKeepSelection, &error)) {
    emit message(error);
    refresh();  // show the values actually in force
  }
}

void PhantomEditor::layerEdited(int row, int col) {
  Phantom p = doc_->phantom();
  Layer& l = p.scene.tissue.layers[row];
  const QString text = layers_->item(row, col)->text().trimmed();
  const RecordField<Layer>& f = layerFields()[col];
  const bool refused = std::visit(
      [&](auto m) {
        using V = std::remove_cvref_t<decltype(l.*m)>;
        if constexpr (std::is_same_v<V, std::string>) {
          l.*m = text.toStdString();
        } else {
          const std::optional<double> v = parseDecimal(text.toStdString());
          if (!v) {
            emit message(QString("layer '%1', %2: '%3' is not a number")
                             .arg(QString::fromStdString(l.name), f.label, text));
            return true;
          }
          l.*m = static_cast<V>(*v);
        }
        return false;
      },
      f.member);
  if (refused) {
    refresh();
    return;
  }
  commit(p, QString("edit layer %1").arg(QString::fromStdString(l.name)));
}

void PhantomEditor::parameterEdited(int row) {
  const PhantomField& f = phantomFields()[row];
  const QString text = params_->item(row, 0)->text().trimmed();
  const std::optional<double> v = parseDecimal(text.toStdString());
  if (!v) {
    emit message(QString("%1: '%2' is not a number").arg(f.label, text));
    refresh();
    return;
  }
  Phantom p = doc_->phantom();
  f.set(p.scene, *v);
  commit(p, QString("edit %1").arg(f.label));
}

QString PhantomEditor::warningText() const { return warnings_->text(); }

}  // namespace needlelab::ui
