#include "panels/charts_panel.h"

#include <QLabel>

namespace needlelab::ui {

ChartsPanel::ChartsPanel(QWidget* parent) : QTabWidget(parent), charts_(std::make_unique<RunCharts>(this)) {
  addTab(charts_->tip().widget(), tr("Tip"));
  addTab(charts_->inputs().widget(), tr("Inputs"));
  addTab(charts_->error().widget(), tr("Lateral error"));
  // cond(J), and the limits that acted on a chart of their own (a row per run and limit,
  // named for its run): beneath cond(J) both were too low to read at 1280×800.
  addTab(charts_->conditioning().widget(), tr("cond(J)"));
  addTab(charts_->limits().widget(), tr("Limits"));
  setTabToolTip(0, tr("Tip deflection against depth: true tip, measurements, estimate, plan"));
  setTabToolTip(1, tr("Base (blue, solid) and template (orange, dashed) against step"));
  setTabToolTip(2, tr("Lateral error y − y_d against depth"));
  setTabToolTip(3, tr("log₁₀ cond(J) per step"));
  setTabToolTip(4, tr("The steps in which a limit acted: a row per run and limit"));
  setMinimumHeight(200);
  note_ = new QLabel(this);
  note_->setObjectName("charts_note");
  note_->setStyleSheet("QLabel { color: #a05a00; padding: 0 6px; }");
  note_->setVisible(false);
  setCornerWidget(note_, Qt::TopRightCorner);
}

void ChartsPanel::setNote(const QString& text, const QString& details) {
  note_->setText(text);
  note_->setToolTip(details);
  note_->setVisible(!text.isEmpty());
}

QString ChartsPanel::note() const { return note_->text(); }
QString ChartsPanel::noteDetails() const { return note_->toolTip(); }

ChartsPanel::~ChartsPanel() = default;

}  // namespace needlelab::ui
