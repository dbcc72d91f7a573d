#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <atomic>
#include <functional>
#include <memory>

class QAbstractButton;
class QProgressBar;

namespace needlelab::ui {

/// What a job's work sees: whether it was asked to stop, and a way to report progress.
class JobControl {
 public:
  [[nodiscard]] bool cancelled() const { return cancel_->load(); }
  /// Reports progress (done of total, and a line of text); thread-safe, delivered to the
  /// GUI thread as BackgroundJob::progressed.
  void progress(int done, int total, const QString& text = {}) const { report_(done, total, text); }
  /// The cancel flag as the core's loops take it.
  [[nodiscard]] const std::atomic<bool>* cancelFlag() const { return cancel_.get(); }

 private:
  friend class BackgroundJob;
  std::shared_ptr<std::atomic<bool>> cancel_;
  std::function<void(int, int, const QString&)> report_;
};

/// The window's one way to run long work (the study, a calibration) off the GUI thread:
/// QtConcurrent on the global pool, with progress and cancel, and a completion handler run on
/// the GUI thread. One job at a time per BackgroundJob.
class BackgroundJob : public QObject {
  Q_OBJECT

 public:
  explicit BackgroundJob(QObject* parent = nullptr);
  /// Cancels a running job and waits for it.
  ~BackgroundJob() override;

  /// Starts `work` on a worker thread; when it returns, `done` runs on the GUI thread with the
  /// error it threw (empty if none). False if a job is already running.
  bool start(std::function<void(const JobControl&)> work, std::function<void(const QString& error)> done);
  void cancel();
  [[nodiscard]] bool running() const { return running_; }
  /// The last job was asked to stop.
  [[nodiscard]] bool cancelled() const { return control_.cancelled(); }
  /// Waits for a running job (tests, shutdown).
  void wait();

 signals:
  void progressed(int done, int total, const QString& text);
  void runningChanged(bool running);

 private:
  QFutureWatcher<QString> watcher_;
  JobControl control_;
  std::function<void(const QString&)> done_;
  bool running_ = false;
};

/// A panel's controls of its job: the bar shows its progress; start is enabled while it is
/// idle, cancel while it runs.
void showJobOn(const BackgroundJob& job, QProgressBar* progress, QAbstractButton* start, QAbstractButton* cancel);

}  // namespace needlelab::ui
