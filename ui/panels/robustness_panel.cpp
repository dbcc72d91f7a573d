#include "panels/robustness_panel.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <QLocale>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QSignalBlocker>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include "background_job.h"
#include "campaign_plots.h"
#include "control/registry.h"
#include "control/tip_filter.h"
#include "core_words.h"
#include "dialogs.h"
#include "document.h"
#include "field_words.h"
#include "io/numbers.h"
#include "panels/pick_list.h"
#include "plot/plot.h"
#include "study/variation.h"

namespace needlelab::ui {

namespace {

QStringList splitList(const QString& text) {
  QStringList out;
  for (const QString& s : text.split(',', Qt::SkipEmptyParts)) out << s.trimmed();
  return out;
}

/// The file stem of a box plot, as `study --plots` names it.
QString boxStem(CampaignQuantity q) {
  switch (q) {
    case CampaignQuantity::kPassDistance: return "pass_distance";
    case CampaignQuantity::kBaseEffort: return "p_base";
    case CampaignQuantity::kTemplateEffort: return "p_template";
  }
  return "campaign";
}

/// Fills a combo box with (text, data) items, keeping the current data if it is among them,
/// without signalling the change.
void refill(QComboBox* box, const QList<std::pair<QString, QVariant>>& items) {
  const QVariant current = box->currentData();
  const QSignalBlocker block(box);
  box->clear();
  for (const auto& [text, data] : items) box->addItem(text, data);
  box->setCurrentIndex(std::max(0, box->findData(current)));
}

}  // namespace

RobustnessPanel::RobustnessPanel(Document* doc, QWidget* parent)
    : QWidget(parent), doc_(doc), job_(new BackgroundJob(this)), plot_(makePlot()),
      own_dialogs_(std::make_unique<Dialogs>()) {
  // Close rows and narrow margins: at 1280×800 the dock is about 265 px high.
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  auto* left = new QWidget;
  auto* ll = new QVBoxLayout(left);
  ll->setContentsMargins(0, 0, 0, 0);
  ll->setSpacing(4);

  // Run and cancel first, so that they show however short the dock is.
  auto* buttons = new QHBoxLayout;
  start_ = new QPushButton(tr("Run campaign"));
  start_->setToolTip(tr("Every sample of every chosen target × task × controller, on all processor "
                        "cores, in the background"));
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setToolTip(tr("Stop the campaign (a cancelled campaign shows nothing)"));
  cancel_->setEnabled(false);
  progress_ = new QProgressBar;
  buttons->addWidget(start_);
  buttons->addWidget(cancel_);
  buttons->addWidget(progress_, 1);
  ll->addLayout(buttons);

  // The campaign's fields, two to a row (the dock is wide and short); the controllers' list
  // gets a row of its own.
  auto* grid = new QGridLayout;
  grid->setVerticalSpacing(3);
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(3, 1);
  samples_ = new QSpinBox;
  samples_->setRange(1, 1000000);
  samples_->setValue(50);
  samples_->setToolTip(tr("Samples of the tissue and the sensor noise per target × task × controller"));
  addField(grid, 0, 0, tr("Samples"), samples_);
  seed_ = new QLineEdit("1");
  seed_->setToolTip(tr("Campaign seed: the same seed gives the same samples"));
  addField(grid, 0, 1, tr("Seed"), seed_);
  targets_ = new QLineEdit;
  targets_->setPlaceholderText(tr("all targets"));
  targets_->setToolTip(tr("Comma-separated target ids, or empty for all"));
  addField(grid, 1, 0, tr("Targets"), targets_);
  tasks_ = new QComboBox;
  tasks_->addItem(tr("both tasks"), "path,point");
  tasks_->addItem(tr("point stabilisation"), "point");
  tasks_->addItem(tr("path following"), "path");
  addField(grid, 1, 1, tr("Tasks"), tasks_);
  // Controllers, tissue variation and sensor: the registries' entries, checked in a list.
  controllers_ = new PickList(PickList::controllerEntries(), false);
  controllers_->setText("none,data,data-raw,mech+50,mech-50");
  controllers_->setToolTip(tr("The controllers the campaign runs, each on every target, task and sample"));
  addField(grid, 2, 0, tr("Controllers"), controllers_, 3);
  vary_ = new PickList(PickList::variationEntries(), false);
  vary_->setText("mu:0.3");
  vary_->setToolTip(tr("What varies between the samples' tissues (nothing checked: none)"));
  addField(grid, 3, 0, tr("Tissue variation"), vary_);
  sensor_ = new PickList(PickList::sensorEntries(), true);
  sensor_->setText("gaussian:0.5");
  sensor_->setToolTip(tr("How the tip is measured (one sensor)"));
  addField(grid, 3, 1, tr("Sensor"), sensor_);
  filter_ = new QComboBox;
  QString filters;
  for (const SettingChoice& c : tipFilterChoices().values) {
    filter_->addItem(QString::fromStdString(c.value));
    filters += QString("\n%1: %2").arg(QString::fromStdString(c.value), coreWord(c.help.c_str()));
  }
  filter_->setToolTip(tr("The tip estimate:") + filters);
  addField(grid, 4, 0, tr("Filter"), filter_);
  radius_ = new QDoubleSpinBox;
  radius_->setRange(0.1, 50.0);
  radius_->setValue(5.0);
  radius_->setSuffix(tr(" mm"));
  radius_->setToolTip(tr("A hit: the biopsy core passes within this of the target (5 mm: a 0.5 cm³ lesion)"));
  addField(grid, 4, 1, tr("Lesion radius"), radius_);
  core_ = new QDoubleSpinBox;
  core_->setRange(0.0, 100.0);
  core_->setValue(20.0);
  core_->setSuffix(tr(" mm"));
  core_->setToolTip(tr("Length of the biopsy core, centred on the final tip"));
  addField(grid, 5, 0, tr("Core length"), core_);
  ll->addLayout(grid);
  ll->addStretch(1);
  layout->addWidget(left);

  // The result: the summary table beside one plot of it, chosen above the plot.
  auto* split = new QSplitter(Qt::Horizontal);
  table_ = new QTableWidget(0, 0);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  split->addWidget(table_);
  auto* right = new QWidget;
  auto* rl = new QVBoxLayout(right);
  rl->setContentsMargins(0, 0, 0, 0);
  auto* choose = new QHBoxLayout;
  // Combo boxes that may shrink below their longest entry (the pane is narrow).
  auto shrinking = [](QComboBox* c, const QString& tip) {
    c->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    c->setMinimumContentsLength(6);
    c->setToolTip(tip);
    return c;
  };
  view_ = shrinking(new QComboBox, tr("Box plots over all targets, or the histogram of one target"));
  view_->addItem(tr("box plots"), static_cast<int>(View::kBoxes));
  view_->addItem(tr("histogram"), static_cast<int>(View::kHistogram));
  box_quantity_ = shrinking(new QComboBox, tr("What the box plots show"));
  box_quantity_->addItem(tr("pass distance"), static_cast<int>(CampaignQuantity::kPassDistance));
  box_quantity_->addItem(tr("base effort P"), static_cast<int>(CampaignQuantity::kBaseEffort));
  box_quantity_->addItem(tr("template effort P"), static_cast<int>(CampaignQuantity::kTemplateEffort));
  hist_target_ = shrinking(new QComboBox, tr("The target whose pass distances the histogram counts"));
  hist_target_->hide();
  show_task_ = shrinking(new QComboBox, tr("The task shown"));
  show_task_->addItem(tr("point stabilisation"), "point");
  show_task_->addItem(tr("path following"), "path");
  export_ = new QPushButton(tr("Export plot…"));
  export_->setToolTip(tr("Writes the plot shown as a figure: PNG, SVG or PDF (by the file's suffix), at the size, DPI and type size asked"));
  export_->setEnabled(false);
  choose->addWidget(view_);
  choose->addWidget(box_quantity_);
  choose->addWidget(hist_target_);
  choose->addWidget(show_task_);
  choose->addWidget(export_);
  rl->addLayout(choose);
  rl->addWidget(plot_->widget(), 1);
  split->addWidget(right);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  layout->addWidget(split, 1);

  connect(start_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &RobustnessPanel::cancel);
  connect(export_, &QPushButton::clicked, this, [this] { exportPlot(); });
  connect(view_, &QComboBox::currentIndexChanged, this, [this] {
    const bool boxes = static_cast<View>(view_->currentData().toInt()) == View::kBoxes;
    box_quantity_->setVisible(boxes);
    hist_target_->setVisible(!boxes);
    showPlot();
  });
  for (QComboBox* c : {box_quantity_, hist_target_, show_task_}) {
    connect(c, &QComboBox::currentIndexChanged, this, &RobustnessPanel::showPlot);
  }
  connect(doc_, &Document::resultsChanged, this, &RobustnessPanel::resultsChanged);
  showJobOn(*job_, progress_, start_, cancel_);
}

void RobustnessPanel::addField(QGridLayout* grid, int row, int pair, const QString& label, QWidget* field,
                               int columns) {
  auto* l = new QLabel(label);
  l->setBuddy(field);
  grid->addWidget(l, row, 2 * pair);
  grid->addWidget(field, row, 2 * pair + 1, 1, columns);
}

RobustnessPanel::~RobustnessPanel() = default;

bool RobustnessPanel::running() const { return job_->running(); }
void RobustnessPanel::cancel() { job_->cancel(); }

bool RobustnessPanel::campaign(MonteCarloSpec& spec, QString* error) const {
  spec = MonteCarloSpec{};
  spec.samples = samples_->value();
  const std::optional<unsigned long long> seed = parseUnsigned64(seed_->text().trimmed().toStdString());
  if (!seed) {
    if (error) *error = tr("seed: '%1' is not a non-negative integer").arg(seed_->text());
    return false;
  }
  spec.seed = *seed;
  for (const QString& t : splitList(targets_->text())) {
    const std::optional<int> id = parseInteger(t.toStdString());
    if (!id) {
      if (error) *error = tr("targets: '%1' is not a target id").arg(t);
      return false;
    }
    spec.study.target_ids.push_back(*id);
  }
  spec.study.tasks.clear();
  for (const QString& t : tasks_->currentData().toString().split(',')) {
    spec.study.tasks.push_back(*taskFromName(t.toStdString()));
  }
  // The pick lists' choices, as the command line takes them; a problem is said beside its list.
  auto picked = [error](PickList* list, const QString& field, bool required, const QString& none) {
    QString problem = list->missingParameters();
    if (problem.isEmpty() && required && list->chosen().isEmpty()) problem = none;
    if (problem.isEmpty()) return true;
    list->setProblem(problem);
    if (error) *error = field + ": " + problem;
    return false;
  };
  if (!picked(controllers_, tr("controllers"), true, tr("choose at least one")) ||
      !picked(vary_, tr("tissue variation"), false, {}) ||
      !picked(sensor_, tr("sensor"), true, tr("choose one"))) {
    return false;
  }
  spec.study.controllers.clear();
  for (const QString& c : controllers_->chosen()) {
    if (const QString problem = controllerNameProblem(c.toStdString()); !problem.isEmpty()) {
      controllers_->setProblem(problem);
      if (error) *error = tr("controllers: %1").arg(problem);
      return false;
    }
    spec.study.controllers.push_back(c.toStdString());
  }
  spec.vary = vary_->chosen().isEmpty() ? "none" : vary_->text().toStdString();
  spec.sensor = sensor_->text().toStdString();
  spec.filter = filter_->currentText().toStdString();
  spec.lesion_radius_mm = radius_->value();
  spec.core_length_mm = core_->value();
  try {
    validateMonteCarloSpec(doc_->phantom(), spec);
  } catch (const std::invalid_argument& e) {
    // A variation term or the sensor refused is said beside its list too.
    const std::string what = e.what();
    QString said = QString::fromStdString(what);
    for (const auto& [option, list, field] : {std::tuple{std::string("--vary: "), vary_, tr("tissue variation")},
                                              std::tuple{std::string("--sensor: "), sensor_, tr("sensor")}}) {
      if (what.rfind(option, 0) != 0) continue;
      const QString reason = reasonInWords(what.substr(option.size()));
      list->setProblem(reason);
      said = field + ": " + reason;
    }
    if (error) *error = said;
    return false;
  }
  return true;
}

bool RobustnessPanel::start() {
  MonteCarloSpec spec;
  QString error;
  if (!campaign(spec, &error)) {
    emit message(tr("campaign not started: %1").arg(error));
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
          emit message(tr("campaign failed: %1").arg(failure));
          return;
        }
        if (job_->cancelled()) {
          emit message(tr("campaign cancelled after %1 sample runs").arg(result->rows.size()));
          return;
        }
        spec_ = spec;
        result_ = std::move(*result);
        showResult();
        doc_->setCampaignResults(rowsOf(result_));  // the table, kept in the session
        emit message(tr("campaign: %1 sample runs").arg(result_.rows.size()));
      });
  if (started) emit message(tr("campaign running…"));
  return started;
}

std::vector<CampaignResultRow> RobustnessPanel::rowsOf(const MonteCarloResult& result) {
  std::vector<CampaignResultRow> rows;
  for (const SampleSummary& s : summarizeSamples(result)) {
    rows.push_back({s.target, s.task, s.controller, s.n, s.success_rate, s.hit_rate, s.pass_distance_p50_mm,
                    s.pass_distance_p95_mm, s.p_base_p95, s.p_template_p95, s.min_stretch_p05});
  }
  return rows;
}

namespace {
/// Rows equal, NaN equal to NaN (a quantile of no values).
bool sameRows(const std::vector<CampaignResultRow>& a, const std::vector<CampaignResultRow>& b) {
  const auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const CampaignResultRow &x = a[i], &y = b[i];
    if (x.target_id != y.target_id || x.task != y.task || x.controller != y.controller || x.n != y.n ||
        !same(x.success_rate, y.success_rate) || !same(x.hit_rate, y.hit_rate) ||
        !same(x.pass_distance_p50_mm, y.pass_distance_p50_mm) ||
        !same(x.pass_distance_p95_mm, y.pass_distance_p95_mm) || !same(x.p_base_p95, y.p_base_p95) ||
        !same(x.p_template_p95, y.p_template_p95) || !same(x.min_stretch_p05, y.min_stretch_p05)) {
      return false;
    }
  }
  return true;
}
}  // namespace

void RobustnessPanel::resultsChanged() {
  // The samples behind the plot stay only while they are the document's campaign (a session
  // keeps the summary table, not the samples).
  if (!result_.rows.empty() && !sameRows(rowsOf(result_), doc_->session().campaign)) {
    result_ = MonteCarloResult{};
    plot_->finishFrame({});
    plot_->setTitle(doc_->session().campaign.empty()
                        ? QString()
                        : tr("A session keeps the campaign's table, not its samples: run it again to plot them"));
    export_->setEnabled(false);
  }
  showTable();
}

void RobustnessPanel::showTable() {
  const std::vector<CampaignResultRow>& summary = doc_->session().campaign;
  const QStringList headers = {tr("Target"), tr("Task"), tr("Controller"), tr("n"), tr("Success [%]"),
                               tr("Hit [%]"), tr("Pass p50 [mm]"), tr("Pass p95 [mm]"),
                               tr("P base p95 [%]"), tr("P template p95 [%]"), tr("λ min p5")};
  table_->clear();
  table_->setColumnCount(static_cast<int>(headers.size()));
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(summary.size()));
  for (int r = 0; r < static_cast<int>(summary.size()); ++r) {
    const CampaignResultRow& s = summary[r];
    const QLocale shown;  // the window's numbers
    const QStringList cells = {QString::number(s.target_id), taskName(s.task),
                               QString::fromStdString(s.controller), QString::number(s.n),
                               shown.toString(100.0 * s.success_rate, 'f', 1),
                               shown.toString(100.0 * s.hit_rate, 'f', 1),
                               shown.toString(s.pass_distance_p50_mm, 'f', 2),
                               shown.toString(s.pass_distance_p95_mm, 'f', 2),
                               shown.toString(s.p_base_p95, 'f', 2),
                               shown.toString(s.p_template_p95, 'f', 2),
                               shown.toString(s.min_stretch_p05, 'f', 3)};
    for (int c = 0; c < cells.size(); ++c) table_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  table_->resizeColumnsToContents();
}

void RobustnessPanel::showResult() {
  // The plot's choices: the campaign's tasks (point stabilisation first) and targets.
  QList<std::pair<QString, QVariant>> tasks;
  for (Task t : {Task::kPointStabilization, Task::kPathFollowing}) {
    if (std::find(spec_.study.tasks.begin(), spec_.study.tasks.end(), t) == spec_.study.tasks.end()) continue;
    tasks.append({t == Task::kPathFollowing ? tr("path following") : tr("point stabilisation"), QVariant(taskName(t))});
  }
  refill(show_task_, tasks);
  QList<std::pair<QString, QVariant>> targets;
  for (const TargetPlan& p : result_.plans) targets.append({tr("target %1").arg(p.target.id), QVariant(p.target.id)});
  refill(hist_target_, targets);
  export_->setEnabled(!result_.rows.empty());
  showPlot();
}

void RobustnessPanel::showPlot() {
  if (result_.rows.empty()) return;
  const Task task = show_task_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  if (static_cast<View>(view_->currentData().toInt()) == View::kHistogram) {
    showPassDistanceHistogram(*plot_, result_, hist_target_->currentData().toInt(), task);
  } else {
    showCampaignBoxes(*plot_, result_, task, static_cast<CampaignQuantity>(box_quantity_->currentData().toInt()));
  }
}

bool RobustnessPanel::exportPlot() {
  if (result_.rows.empty()) return false;
  // Named as `study --plots` names it.
  const QString task = show_task_->currentData().toString();
  QString suggested = static_cast<View>(view_->currentData().toInt()) == View::kHistogram
                          ? QString("pass_distance_hist_%1_%2.png").arg(hist_target_->currentData().toInt()).arg(task)
                          : QString("%1_%2.png").arg(boxStem(static_cast<CampaignQuantity>(box_quantity_->currentData().toInt())), task);
  if (!last_export_dir_.isEmpty()) suggested = QDir(last_export_dir_).filePath(suggested);
  Dialogs& dialogs = **dialogs_;
  const QString f = dialogs.saveFile(this, tr("Export plot"), suggested, tr("PNG (*.png);;SVG (*.svg);;PDF (*.pdf)"));
  if (f.isEmpty()) return false;
  last_export_dir_ = QFileInfo(f).absolutePath();
  FigureOptions figure = figure_;
  if (!dialogs.chooseFigure(this, tr("Export plot: the figure"), &figure)) return false;
  figure_ = figure;
  QString err;
  if (!plot_->exportFigure(f, figure, &err)) {
    dialogs.warn(this, tr("Export plot"), err);
    return false;
  }
  emit message(tr("plot written to %1").arg(f));
  return true;
}

}  // namespace needlelab::ui
