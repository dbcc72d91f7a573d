#include "panels/study_panel.h"

#include <algorithm>

#include <QApplication>
#include <QLocale>
#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <memory>

#include "core_words.h"
#include "background_job.h"
#include "control/registry.h"
#include "document.h"
#include "field_words.h"
#include "io/numbers.h"
#include "panels/pick_list.h"

namespace needlelab::ui {

StudyPanel::StudyPanel(Document* doc, QWidget* parent)
    : QWidget(parent), doc_(doc), job_(new BackgroundJob(this)) {
  auto* layout = new QVBoxLayout(this);
  // What to run: targets × tasks × controllers.
  auto* choice = new QHBoxLayout;
  targets_ = new QLineEdit;
  targets_->setPlaceholderText(tr("all"));
  targets_->setToolTip(tr("Biopsy target ids to run, comma-separated (e.g. 8,9); empty: every target "
                          "of the phantom"));
  path_ = new QCheckBox(tr("path"));
  path_->setChecked(true);
  path_->setToolTip(tr("Path following: the goal moves along the planned path ahead of the tip"));
  point_ = new QCheckBox(tr("point"));
  point_->setChecked(true);
  point_->setToolTip(tr("Point stabilisation: the goal is the target at every step"));
  // The controllers: the registry's, checked in a list (the paper's four at first).
  const StudySpec defaults;
  QStringList names;
  for (const std::string& c : defaults.controllers) names << QString::fromStdString(c);
  controllers_ = new PickList(PickList::controllerEntries(), false);
  controllers_->setText(names.join(","));
  controllers_->setToolTip(tr("The controllers the study runs, each on every target and task"));
  auto* controllers_label = new QLabel(tr("Controllers"));
  controllers_label->setBuddy(controllers_);
  choice->addWidget(new QLabel(tr("Targets")));
  choice->addWidget(targets_, 1);
  choice->addWidget(new QLabel(tr("Tasks")));
  choice->addWidget(path_);
  choice->addWidget(point_);
  choice->addWidget(controllers_label);
  choice->addWidget(controllers_, 3);
  layout->addLayout(choice);

  auto* bar = new QHBoxLayout;
  start_ = new QPushButton(tr("Run the study"));
  start_->setToolTip(tr("Every chosen biopsy target × task × controller, on all processor cores, in "
                        "the background (Run menu)"));
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setEnabled(false);
  cancel_->setToolTip(tr("Stop the study; the finished runs are kept"));
  task_ = new QComboBox;
  task_->addItem(tr("point stabilisation"), "point");
  task_->addItem(tr("path following"), "path");
  task_->setToolTip(tr("Which task the table shows"));
  progress_ = new QProgressBar;
  progress_->setToolTip(tr("Runs finished of the study's runs"));
  bar->addWidget(start_);
  bar->addWidget(cancel_);
  bar->addWidget(new QLabel(tr("show")));
  bar->addWidget(task_);
  bar->addWidget(progress_);
  layout->addLayout(bar);
  table_ = new QTableWidget(0, 0);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);

  connect(start_, &QPushButton::clicked, this, &StudyPanel::start);
  connect(cancel_, &QPushButton::clicked, this, &StudyPanel::cancel);
  // A click on a row, or a row selected from the keyboard, shows its runs.
  connect(table_, &QTableWidget::cellClicked, this, &StudyPanel::showRow);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    // A click shows its row on release (cellClicked). A row selected from the keyboard shows
    // it here; a table that takes the focus only makes a cell current (nothing selected), and
    // a refill is nobody's choice: neither shows a row.
    if (QApplication::mouseButtons() != Qt::NoButton || filling_) return;
    const QList<QTableWidgetSelectionRange> chosen = table_->selectedRanges();
    if (chosen.isEmpty()) return;
    const int row = table_->currentRow() >= 0 ? table_->currentRow() : chosen.front().topRow();
    showRow(row, std::max(0, table_->currentColumn()));
  });
  connect(task_, &QComboBox::currentIndexChanged, this, &StudyPanel::fill);
  connect(doc_, &Document::resultsChanged, this, &StudyPanel::resultsChanged);
  showJobOn(*job_, progress_, start_, cancel_);
}

StudyPanel::~StudyPanel() = default;

bool StudyPanel::running() const { return job_->running(); }

StudySpec StudyPanel::spec() const {
  StudySpec spec;
  const QString targets = targets_->text().trimmed();
  if (!targets.isEmpty()) {
    for (const QString& item : targets.split(',')) {
      const std::optional<int> id = parseInteger(item.trimmed().toStdString());
      if (!id) throw std::invalid_argument(tr("Targets: '%1' is not a target id").arg(item.trimmed()).toStdString());
      spec.target_ids.push_back(*id);
    }
  }
  spec.tasks.clear();
  if (path_->isChecked()) spec.tasks.push_back(Task::kPathFollowing);
  if (point_->isChecked()) spec.tasks.push_back(Task::kPointStabilization);
  if (spec.tasks.empty()) throw std::invalid_argument(tr("Tasks: choose path, point or both").toStdString());
  // The names as the command line takes them, in the order checked.
  spec.controllers.clear();
  for (const QString& item : controllers_->chosen()) spec.controllers.push_back(item.toStdString());
  if (spec.controllers.empty()) throw std::invalid_argument(controllersProblem().toStdString());
  if (const QString missing = controllers_->missingParameters(); !missing.isEmpty()) {
    throw std::invalid_argument(tr("Controllers: %1").arg(missing).toStdString());
  }
  for (const std::string& c : spec.controllers) {
    if (const QString problem = controllerNameProblem(c); !problem.isEmpty()) {
      throw std::invalid_argument(tr("Controllers: %1").arg(problem).toStdString());
    }
  }
  validateStudySpec(doc_->phantom(), spec);
  return spec;
}

QString StudyPanel::controllersProblem() { return tr("Controllers: choose at least one"); }

void StudyPanel::setChoice(const QString& targets, bool path, bool point, const QString& controllers) {
  targets_->setText(targets);
  path_->setChecked(path);
  point_->setChecked(point);
  controllers_->setText(controllers);
}

void StudyPanel::start() {
  StudySpec spec;
  try {
    spec = this->spec();
  } catch (const std::invalid_argument& e) {
    // A problem with the controllers is said beside their list too.
    const QString what = QString::fromStdString(e.what());
    if (what.startsWith(tr("Controllers"))) controllers_->setProblem(what.section(": ", 1));
    emit message(tr("study not started: %1").arg(what));
    return;
  }
  auto results = std::make_shared<std::vector<RunResult>>();
  const Phantom phantom = doc_->phantom();
  progress_->setValue(0);
  const bool started = job_->start(
      [phantom, spec, results](const JobControl& control) {
        *results = runStudy(phantom, spec, [&](int done, int total) { control.progress(done, total); },
                            control.cancelFlag());
      },
      [this, results](const QString& error) {
        if (!error.isEmpty()) {
          emit message(tr("study failed: %1").arg(error));
          return;
        }
        results_ = std::move(*results);
        doc_->setStudyResults(rowsOf(results_));  // the table, kept in the session
        int ok = 0;
        for (const RunResult& r : results_) ok += r.success();
        emit message(job_->cancelled()
                         ? tr("study cancelled: %1 runs finished").arg(results_.size())
                         : tr("study: %1 of %2 runs reached the goal").arg(ok).arg(results_.size()));
      });
  if (started) emit message(tr("study running…"));
}

void StudyPanel::cancel() { job_->cancel(); }

Task StudyPanel::shownTask() const {
  return task_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
}

std::vector<StudyResultRow> StudyPanel::rowsOf(const std::vector<RunResult>& results) {
  std::vector<StudyResultRow> rows;
  for (const RunResult& r : results) {
    rows.push_back({r.plan.target.id, r.plan.target.depth_mm, r.plan.target.y_mm, r.task, r.controller,
                    r.effort.p_base,
                    r.effort.template_held ? std::optional<double>(r.effort.p_template) : std::nullopt, r.stop});
  }
  return rows;
}

void StudyPanel::resultsChanged() {
  // The runs behind the table stay only while they are the document's (not after another
  // session was opened: a session keeps the table, not the runs).
  if (rowsOf(results_) != doc_->session().study) results_.clear();
  fill();
}

void StudyPanel::fill() {
  const Task task = shownTask();
  const std::vector<StudyResultRow>& rows = doc_->session().study;
  QStringList controllers;
  QList<int> targets;
  for (const StudyResultRow& r : rows) {
    if (!controllers.contains(QString::fromStdString(r.controller))) controllers << QString::fromStdString(r.controller);
    if (!targets.contains(r.target_id)) targets << r.target_id;
  }
  columns_ = controllers;
  filling_ = true;
  table_->clear();
  table_->setColumnCount(3 + static_cast<int>(controllers.size()));
  // Each column named for what it holds: the target's depth x and its lateral position y.
  QStringList headers = {tr("Target"), tr("Depth x [mm]"), tr("Target y [mm]")};
  for (const QString& c : controllers) headers << tr("%1: P base / template [% of depth]").arg(c);
  table_->setHorizontalHeaderLabels(headers);
  table_->horizontalHeaderItem(1)->setToolTip(tr("The target's depth along the insertion axis"));
  table_->horizontalHeaderItem(2)->setToolTip(
      tr("The target's lateral position y on the slice (not the needle's deflection)"));
  table_->setRowCount(static_cast<int>(targets.size()));
  for (int row = 0; row < targets.size(); ++row) {
    for (const StudyResultRow& r : rows) {
      if (r.target_id != targets[row] || r.task != task) continue;
      table_->setItem(row, 0, new QTableWidgetItem(QString::number(r.target_id)));
      const QLocale shown;  // the window's numbers (the id in column 0 stays plain: showRow reads it)
      table_->setItem(row, 1, new QTableWidgetItem(shown.toString(r.depth_mm, 'f', 2)));
      table_->setItem(row, 2, new QTableWidgetItem(shown.toString(r.y_mm, 'f', 2)));
      const int col = 3 + static_cast<int>(controllers.indexOf(QString::fromStdString(r.controller)));
      const bool success = r.stop == StopReason::kGoalReached;
      auto* item = new QTableWidgetItem(
          QString("%1 / %2%3")
              .arg(shown.toString(r.p_base, 'f', 2))
              .arg(r.p_template ? shown.toString(*r.p_template, 'f', 2) : tr("n/a"))
              .arg(success ? QString() : QString::fromUtf8(" ✗ ") + coreWord(stopReasonText(r.stop))));
      if (!success) item->setForeground(Qt::red);
      table_->setItem(row, col, item);
    }
  }
  for (int c = 3; c < table_->columnCount(); ++c) {
    table_->horizontalHeaderItem(c)->setToolTip(
        tr("Effort P: the largest lateral excursion of the base / of the template from its start "
           "during the run, in % of the target depth (the paper's Table II); ✗ and the reason when "
           "the run failed; n/a: the template never held the needle (disabled), so it has no effort; "
           "a click on a cell shows the run on the charts and sets the controller dock to it"));
  }
  table_->resizeColumnsToContents();
  filling_ = false;
}

void StudyPanel::showRow(int row, int column) {
  if (row < 0 || !table_->item(row, 0)) return;
  const int id = table_->item(row, 0)->text().toInt();
  const Task task = shownTask();
  // The clicked cell's controller, if it is in a controller's column.
  const QString controller = column >= 3 && column - 3 < columns_.size() ? columns_[column - 3] : QString();
  std::vector<RunResult> runs;
  int chosen = -1;
  for (const RunResult& r : results_) {
    if (r.plan.target.id != id || r.task != task) continue;
    if (!controller.isEmpty() && QString::fromStdString(r.controller) == controller) chosen = static_cast<int>(runs.size());
    runs.push_back(r);
  }
  if (runs.empty()) {
    emit message(tr("target %1: a session keeps the study's table, not its runs; run the study again "
                    "to chart them").arg(id));
    return;
  }
  emit runsSelected(runs, tr("study runs of target %1 (%2)").arg(id).arg(taskName(task)), chosen);
}

}  // namespace needlelab::ui
