#include "panels/study_panel.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <memory>

#include "background_job.h"
#include "document.h"

namespace needlelab::ui {

StudyPanel::StudyPanel(Document* doc, QWidget* parent)
    : QWidget(parent), doc_(doc), job_(new BackgroundJob(this)) {
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  start_ = new QPushButton("Run the study of all targets");
  start_->setToolTip("Every target × task × controller (data, data-raw, mech+50, mech-50) on all "
                     "processor cores, in the background");
  cancel_ = new QPushButton("Cancel");
  cancel_->setEnabled(false);
  task_ = new QComboBox;
  task_->addItem("point stabilisation", "point");
  task_->addItem("path following", "path");
  progress_ = new QProgressBar;
  bar->addWidget(start_);
  bar->addWidget(cancel_);
  bar->addWidget(new QLabel("show"));
  bar->addWidget(task_);
  bar->addWidget(progress_);
  layout->addLayout(bar);
  table_ = new QTableWidget(0, 0);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);

  connect(start_, &QPushButton::clicked, this, &StudyPanel::start);
  connect(cancel_, &QPushButton::clicked, this, &StudyPanel::cancel);
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) { showRow(row); });
  connect(task_, &QComboBox::currentIndexChanged, this, &StudyPanel::fill);
  connect(job_, &BackgroundJob::progressed, this, [this](int done, int total, const QString&) {
    progress_->setMaximum(total);
    progress_->setValue(done);
  });
  connect(job_, &BackgroundJob::runningChanged, this, [this](bool running) {
    start_->setEnabled(!running);
    cancel_->setEnabled(running);
  });
}

StudyPanel::~StudyPanel() = default;

bool StudyPanel::running() const { return job_->running(); }

void StudyPanel::start() {
  auto results = std::make_shared<std::vector<RunResult>>();
  const Phantom phantom = doc_->phantom();
  progress_->setValue(0);
  const bool started = job_->start(
      [phantom, results](const JobControl& control) {
        *results = runStudy(phantom, StudySpec{}, [&](int done, int total) { control.progress(done, total); },
                            control.cancelFlag());
      },
      [this, results](const QString& error) {
        if (!error.isEmpty()) {
          emit message("study failed: " + error);
          return;
        }
        results_ = std::move(*results);
        fill();
        int ok = 0;
        for (const RunResult& r : results_) ok += r.success();
        emit message(job_->cancelled()
                         ? QString("study cancelled: %1 runs finished").arg(results_.size())
                         : QString("study: %1 of %2 runs reached the goal").arg(ok).arg(results_.size()));
      });
  if (started) emit message("study running…");
}

void StudyPanel::cancel() { job_->cancel(); }

Task StudyPanel::shownTask() const {
  return task_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
}

void StudyPanel::fill() {
  const Task task = shownTask();
  QStringList controllers;
  QList<int> targets;
  for (const RunResult& r : results_) {
    if (!controllers.contains(QString::fromStdString(r.controller))) controllers << QString::fromStdString(r.controller);
    if (!targets.contains(r.plan.target.id)) targets << r.plan.target.id;
  }
  table_->clear();
  table_->setColumnCount(3 + static_cast<int>(controllers.size()));
  QStringList headers = {"Target", "Depth [mm]", "Deflection [mm]"};
  for (const QString& c : controllers) headers << c + "  P base / template [%]";
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(targets.size()));
  for (int row = 0; row < targets.size(); ++row) {
    for (const RunResult& r : results_) {
      if (r.plan.target.id != targets[row] || r.task != task) continue;
      table_->setItem(row, 0, new QTableWidgetItem(QString::number(r.plan.target.id)));
      table_->setItem(row, 1, new QTableWidgetItem(QString::number(r.plan.target.depth_mm, 'f', 2)));
      table_->setItem(row, 2, new QTableWidgetItem(QString::number(r.plan.target.y_mm, 'f', 2)));
      const int col = 3 + static_cast<int>(controllers.indexOf(QString::fromStdString(r.controller)));
      auto* item = new QTableWidgetItem(QString("%1 / %2%3")
                                            .arg(r.effort.p_base, 0, 'f', 2)
                                            .arg(r.effort.p_template, 0, 'f', 2)
                                            .arg(r.success() ? "" : QString(" ✗ ") + stopReasonName(r.stop)));
      if (!r.success()) item->setForeground(Qt::red);
      table_->setItem(row, col, item);
    }
  }
  table_->resizeColumnsToContents();
}

void StudyPanel::showRow(int row) {
  if (row < 0 || !table_->item(row, 0)) return;
  const int id = table_->item(row, 0)->text().toInt();
  const Task task = shownTask();
  std::vector<RunResult> runs;
  for (const RunResult& r : results_) {
    if (r.plan.target.id == id && r.task == task) runs.push_back(r);
  }
  emit runsSelected(runs, QString("study runs of target %1 (%2)").arg(id).arg(taskName(task)));
}

}  // namespace needlelab::ui
