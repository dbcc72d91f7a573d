#include "panels/phantom_editor.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "document.h"
#include "io/numbers.h"
#include "panels/table_refill.h"

namespace needlelab::ui {

namespace {

// The parameter table's rows.
const PhantomField kFields[] = {
    {"needle length", "mm", "Free length from the base clamp to the tip",
     [](const Scene& s) { return s.needle.length_mm; }, [](Scene& s, double v) { s.needle.length_mm = v; }},
    {"outer diameter", "mm", "18 G is 1.27 mm",
     [](const Scene& s) { return s.needle.outer_diameter_mm; },
     [](Scene& s, double v) { s.needle.outer_diameter_mm = v; }},
    {"inner diameter", "mm", "0 for a solid needle",
     [](const Scene& s) { return s.needle.inner_diameter_mm; },
     [](Scene& s, double v) { s.needle.inner_diameter_mm = v; }},
    {"Young's modulus", "MPa", "Steel: 200 000 MPa",
     [](const Scene& s) { return s.needle.youngs_modulus_mpa; },
     [](Scene& s, double v) { s.needle.youngs_modulus_mpa = v; }},
    {"element length", "mm", "Target length of one beam element (smaller: finer mesh, slower)",
     [](const Scene& s) { return s.needle.element_length_mm; },
     [](Scene& s, double v) { s.needle.element_length_mm = v; }},
    {"template x", "mm", "Position of the template before the skin (≤ 0)",
     [](const Scene& s) { return s.needle_template.x_mm; },
     [](Scene& s, double v) { s.needle_template.x_mm = v; }},
    {"template enabled", "0/1", "1: the template holds the needle; 0: no template",
     [](const Scene& s) { return s.needle_template.enabled ? 1.0 : 0.0; },
     [](Scene& s, double v) { s.needle_template.enabled = v != 0.0; }},
    {"template clearance", "mm",
     "The template is inactive while it is closer than this to the base clamp",
     [](const Scene& s) { return s.needle_template.min_arclength_from_base_mm; },
     [](Scene& s, double v) { s.needle_template.min_arclength_from_base_mm = v; }},
    {"template hole pitch", "mm", "Distance between the template's rows of holes (5 mm is usual)",
     [](const Scene& s) { return s.needle_template.hole_pitch_mm; },
     [](Scene& s, double v) { s.needle_template.hole_pitch_mm = v; }},
    {"template row 0 y", "mm", "Lateral position of the template's reference row (row 0)",
     [](const Scene& s) { return s.needle_template.reference_row_y_mm; },
     [](Scene& s, double v) { s.needle_template.reference_row_y_mm = v; }},
    {"bevel offset b", "mm", "Offset of each new contact point; its sign is the bevel's direction",
     [](const Scene& s) { return s.bevel.offset_mm; }, [](Scene& s, double v) { s.bevel.offset_mm = v; }},
    {"contact interval Δc", "mm", "Distance between contact points as the tip advances",
     [](const Scene& s) { return s.bevel.contact_interval_mm; },
     [](Scene& s, double v) { s.bevel.contact_interval_mm = v; }},
    {"smoothing w", "", "Weight of the tip's deflection in a new contact point (0–1)",
     [](const Scene& s) { return s.bevel.smoothing; }, [](Scene& s, double v) { s.bevel.smoothing = v; }},
    {"stretch clamp λ_min", "", "Lower clamp of the tissue stretch in the force law",
     [](const Scene& s) { return s.tissue.lambda_min; }, [](Scene& s, double v) { s.tissue.lambda_min = v; }},
    {"over-compression λ_warn", "", "Stretch below which the shaft is flagged over-compressed",
     [](const Scene& s) { return s.tissue.lambda_warn; },
     [](Scene& s, double v) { s.tissue.lambda_warn = v; }},
};

const LayerField kLayerFields[] = {
    {"start", "mm", "Layer begins at this depth from the skin",
     [](const Layer& l) { return l.x_start_mm; }, [](Layer& l, double v) { l.x_start_mm = v; }},
    {"end", "mm", "Layer ends at this depth", [](const Layer& l) { return l.x_end_mm; },
     [](Layer& l, double v) { l.x_end_mm = v; }},
    {"μ", "Pa", "Ogden shear modulus (stiffness)", [](const Layer& l) { return l.mu_pa; },
     [](Layer& l, double v) { l.mu_pa = v; }},
    {"α", "", "Ogden exponent (strain hardening)", [](const Layer& l) { return l.alpha; },
     [](Layer& l, double v) { l.alpha = v; }},
    {"t_ref", "mm", "Undeformed tissue extent in the compression direction",
     [](const Layer& l) { return l.t_ref_mm; }, [](Layer& l, double v) { l.t_ref_mm = v; }},
};

QString withUnit(const char* label, const char* unit) {
  return *unit ? QString("%1 [%2]").arg(label, unit) : QString(label);
}

}  // namespace

std::span<const PhantomField> phantomFields() { return kFields; }
std::span<const LayerField> layerFields() { return kLayerFields; }

PhantomEditor::PhantomEditor(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* layout = new QVBoxLayout(this);
  layers_ = new QTableWidget(0, 1 + static_cast<int>(std::size(kLayerFields)));
  QStringList headers = {"name"};
  for (const LayerField& f : kLayerFields) headers << withUnit(f.label, f.unit);
  layers_->setHorizontalHeaderLabels(headers);
  for (int c = 0; c < static_cast<int>(std::size(kLayerFields)); ++c) {
    layers_->horizontalHeaderItem(c + 1)->setToolTip(kLayerFields[c].help);
  }
  layers_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layers_->verticalHeader()->setVisible(false);
  layout->addWidget(new QLabel("Tissue layers"));
  layout->addWidget(layers_);

  params_ = new QTableWidget(static_cast<int>(std::size(kFields)), 1);
  params_->setHorizontalHeaderLabels({"value"});
  params_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  // The values stay visible in a narrow dock: long names are cut, and in full in tooltips.
  params_->horizontalHeader()->setMinimumSectionSize(80);
  params_->verticalHeader()->setMaximumWidth(190);
  QStringList rows;
  for (const PhantomField& f : kFields) rows << withUnit(f.label, f.unit);
  params_->setVerticalHeaderLabels(rows);
  for (int r = 0; r < static_cast<int>(std::size(kFields)); ++r) {
    params_->verticalHeaderItem(r)->setToolTip(kFields[r].help);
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
      layers_->setItem(r, 0, new QTableWidgetItem(QString::fromStdString(layers[r].name)));
      for (int c = 0; c < static_cast<int>(std::size(kLayerFields)); ++c) {
        layers_->setItem(r, c + 1, new QTableWidgetItem(QString::number(kLayerFields[c].get(layers[r]))));
      }
    }
  }
  const QSignalBlocker block(params_);
  for (int r = 0; r < static_cast<int>(std::size(kFields)); ++r) {
    params_->setItem(r, 0, new QTableWidgetItem(QString::number(kFields[r].get(doc_->phantom().scene))));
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
  if (col == 0) {
    l.name = text.toStdString();
  } else {
    const std::optional<double> v = parseDecimal(text.toStdString());
    const LayerField& f = kLayerFields[col - 1];
    if (!v) {
      emit message(QString("layer '%1', %2: '%3' is not a number")
                       .arg(QString::fromStdString(l.name), f.label, text));
      refresh();
      return;
    }
    f.set(l, *v);
  }
  commit(p, QString("edit layer %1").arg(QString::fromStdString(l.name)));
}

void PhantomEditor::parameterEdited(int row) {
  const PhantomField& f = kFields[row];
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

}  // namespace needlelab::ui
