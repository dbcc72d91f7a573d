#include "panels/robustness_panel.h"

#include <algorithm>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include "background_job.h"
#include "campaign_plots.h"
#include "control/registry.h"
#include "control/tip_filter.h"
#include "document.h"
#include "io/numbers.h"
#include "plot/plot.h"
#include "study/variation.h"

namespace needlelab::ui {

namespace {

QStringList splitList(const QString& text) {
  QStringList out;
  for (const QString& s : text.split(',', Qt::SkipEmptyParts)) out << s.trimmed();
  return out;
}

}  // namespace

RobustnessPanel::RobustnessPanel(Document* doc, QWidget* parent)
    : QWidget(parent), doc_(doc), job_(new BackgroundJob(this)), plot_(makePlot()) {
  auto* layout = new QHBoxLayout(this);
  auto* left = new QWidget;
  auto* form = new QFormLayout(left);
  samples_ = new QSpinBox;
  samples_->setRange(1, 1000000);
  samples_->setValue(50);
  samples_->setToolTip("Samples of the tissue and the sensor noise per target × task × controller");
  form->addRow("Samples", samples_);
  seed_ = new QLineEdit("1");
  seed_->setToolTip("Campaign seed: the same seed gives the same samples");
  form->addRow("Seed", seed_);
  targets_ = new QLineEdit;
  targets_->setPlaceholderText("all targets");
  targets_->setToolTip("Comma-separated target ids, or empty for all");
  form->addRow("Targets", targets_);
  tasks_ = new QComboBox;
  tasks_->addItem("both tasks", "path,point");
  tasks_->addItem("point stabilisation", "point");
  tasks_->addItem("path following", "path");
  form->addRow("Tasks", tasks_);
  controllers_ = new QLineEdit("none,data,data-raw,mech+50,mech-50");
  QString kinds;
  for (const ControllerKind& k : controllerKinds()) kinds += QString("\n%1: %2").arg(k.names, k.summary);
  controllers_->setToolTip("Controllers, comma-separated:" + kinds);
  form->addRow("Controllers", controllers_);
  vary_ = new QLineEdit("mu:0.3");
  QString terms;
  for (const VariationKind& k : variationKinds()) terms += QString("\n%1: %2").arg(k.syntax, k.summary);
  vary_->setToolTip("Tissue variation, comma-separated, or none:" + terms);
  form->addRow("Tissue variation", vary_);
  sensor_ = new QComboBox;
  sensor_->setEditable(true);
  QString sensors;
  for (const SettingChoice& c : sensorChoices().values) {
    sensor_->addItem(QString::fromStdString(c.value));
    sensor_->setItemData(sensor_->count() - 1, QString::fromStdString(c.help), Qt::ToolTipRole);
  }
  for (const SensorKind& k : sensorKinds()) sensors += QString("\n%1: %2").arg(k.syntax, k.summary);
  sensor_->setCurrentIndex(std::max(0, sensor_->findText("gaussian:0.5")));
  sensor_->setToolTip("How the tip is measured (other parameters can be typed):" + sensors);
  form->addRow("Sensor", sensor_);
  filter_ = new QComboBox;
  QString filters;
  for (const SettingChoice& c : tipFilterChoices().values) {
    filter_->addItem(QString::fromStdString(c.value));
    filters += QString("\n%1: %2").arg(QString::fromStdString(c.value), QString::fromStdString(c.help));
  }
  filter_->setToolTip("The tip estimate:" + filters);
  form->addRow("Filter", filter_);
  radius_ = new QDoubleSpinBox;
  radius_->setRange(0.1, 50.0);
  radius_->setValue(5.0);
  radius_->setSuffix(" mm");
  radius_->setToolTip("A hit: the biopsy core passes within this of the target (5 mm: a 0.5 cm³ lesion)");
  form->addRow("Lesion radius", radius_);
  core_ = new QDoubleSpinBox;
  core_->setRange(0.0, 100.0);
  core_->setValue(20.0);
  core_->setSuffix(" mm");
  core_->setToolTip("Length of the biopsy core, centred on the final tip");
  form->addRow("Core length", core_);
  auto* buttons = new QHBoxLayout;
  start_ = new QPushButton("Run campaign");
  cancel_ = new QPushButton("Cancel");
  cancel_->setEnabled(false);
  buttons->addWidget(start_);
  buttons->addWidget(cancel_);
  form->addRow(buttons);
  progress_ = new QProgressBar;
  form->addRow(progress_);
  layout->addWidget(left);

  auto* split = new QSplitter(Qt::Horizontal);
  table_ = new QTableWidget(0, 0);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  split->addWidget(table_);
  auto* right = new QWidget;
  auto* rl = new QVBoxLayout(right);
  auto* choose = new QHBoxLayout;
  box_quantity_ = new QComboBox;
  box_quantity_->addItem("pass distance", static_cast<int>(CampaignQuantity::kPassDistance));
  box_quantity_->addItem("base effort P", static_cast<int>(CampaignQuantity::kBaseEffort));
  box_quantity_->addItem("template effort P", static_cast<int>(CampaignQuantity::kTemplateEffort));
  box_task_ = new QComboBox;
  box_task_->addItem("point stabilisation", "point");
  box_task_->addItem("path following", "path");
  choose->addWidget(box_quantity_);
  choose->addWidget(box_task_);
  rl->addLayout(choose);
  rl->addWidget(plot_->widget());
  split->addWidget(right);
  layout->addWidget(split, 1);

  connect(start_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &RobustnessPanel::cancel);
  connect(box_quantity_, &QComboBox::currentIndexChanged, this, &RobustnessPanel::showBoxes);
  connect(box_task_, &QComboBox::currentIndexChanged, this, &RobustnessPanel::showBoxes);
  showJobOn(*job_, progress_, start_, cancel_);
}

RobustnessPanel::~RobustnessPanel() = default;

bool RobustnessPanel::running() const { return job_->running(); }
void RobustnessPanel::cancel() { job_->cancel(); }

bool RobustnessPanel::campaign(MonteCarloSpec& spec, QString* error) const {
  spec = MonteCarloSpec{};
  spec.samples = samples_->value();
  const std::optional<unsigned long long> seed = parseUnsigned64(seed_->text().trimmed().toStdString());
  if (!seed) {
    if (error) *error = "seed: '" + seed_->text() + "' is not a non-negative integer";
    return false;
  }
  spec.seed = *seed;
  for (const QString& t : splitList(targets_->text())) {
    const std::optional<int> id = parseInteger(t.toStdString());
    if (!id) {
      if (error) *error = "targets: '" + t + "' is not a target id";
      return false;
    }
    spec.study.target_ids.push_back(*id);
  }
  spec.study.tasks.clear();
  for (const QString& t : tasks_->currentData().toString().split(',')) {
    spec.study.tasks.push_back(*taskFromName(t.toStdString()));
  }
  spec.study.controllers.clear();
  for (const QString& c : splitList(controllers_->text())) spec.study.controllers.push_back(c.toStdString());
  spec.vary = vary_->text().trimmed().isEmpty() ? "none" : vary_->text().trimmed().toStdString();
  spec.sensor = sensor_->currentText().trimmed().toStdString();
  spec.filter = filter_->currentText().toStdString();
  spec.lesion_radius_mm = radius_->value();
  spec.core_length_mm = core_->value();
  try {
    validateMonteCarloSpec(doc_->phantom(), spec);
  } catch (const std::invalid_argument& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  return true;
}

bool RobustnessPanel::start() {
  MonteCarloSpec spec;
  QString error;
  if (!campaign(spec, &error)) {
    emit message("campaign not started: " + error);
    return false;
  }
  auto result = std::make_shared<MonteCarloResult>();
  const Phantom phantom = doc_->phantom();
  progress_->setValue(0);
  const bool started = job_->start(
      [phantom, spec, result](const JobControl& control) {
        *result = runMonteCarlo(phantom, spec, [&](int done, int total) { control.progress(done, total); },
                                control.cancelFlag());
      },
      [this, spec, result](const QString& failure) {
        if (!failure.isEmpty()) {
          emit message("campaign failed: " + failure);
          return;
        }
        if (job_->cancelled()) {
          emit message(QString("campaign cancelled after %1 sample runs").arg(result->rows.size()));
          return;
        }
        spec_ = spec;
        result_ = std::move(*result);
        showResult();
        emit message(QString("campaign: %1 sample runs").arg(result_.rows.size()));
      });
  if (started) emit message("campaign running…");
  return started;
}

void RobustnessPanel::showResult() {
  const std::vector<SampleSummary> summary = summarizeSamples(result_);
  const QStringList headers = {"Target", "Task", "Controller", "n", "Success [%]", "Hit [%]",
                               "Pass p50 [mm]", "Pass p95 [mm]", "P base p95 [%]",
                               "P template p95 [%]", "λ min p5"};
  table_->clear();
  table_->setColumnCount(static_cast<int>(headers.size()));
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(summary.size()));
  for (int r = 0; r < static_cast<int>(summary.size()); ++r) {
    const SampleSummary& s = summary[r];
    const QStringList cells = {QString::number(s.target), taskName(s.task),
                               QString::fromStdString(s.controller), QString::number(s.n),
                               QString::number(100.0 * s.success_rate, 'f', 1),
                               QString::number(100.0 * s.hit_rate, 'f', 1),
                               QString::number(s.pass_distance_p50_mm, 'f', 2),
                               QString::number(s.pass_distance_p95_mm, 'f', 2),
                               QString::number(s.p_base_p95, 'f', 2),
                               QString::number(s.p_template_p95, 'f', 2),
                               QString::number(s.min_stretch_p05, 'f', 3)};
    for (int c = 0; c < cells.size(); ++c) table_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  table_->resizeColumnsToContents();
  showBoxes();
}

void RobustnessPanel::showBoxes() {
  if (result_.rows.empty()) return;
  const Task task = box_task_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  showCampaignBoxes(*plot_, result_, task, static_cast<CampaignQuantity>(box_quantity_->currentData().toInt()));
}

}  // namespace needlelab::ui
