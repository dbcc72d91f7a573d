#include "background_job.h"

#include <QAbstractButton>
#include <QProgressBar>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>

namespace needlelab::ui {

BackgroundJob::BackgroundJob(QObject* parent) : QObject(parent) {
  control_.cancel_ = std::make_shared<std::atomic<bool>>(false);
  control_.report_ = [this](int done, int total, const QString& text) {
    QMetaObject::invokeMethod(this, [this, done, total, text] { emit progressed(done, total, text); },
                              Qt::QueuedConnection);
  };
  connect(&watcher_, &QFutureWatcher<QString>::finished, this, [this] {
    running_ = false;
    const QString error = watcher_.result();
    if (done_) done_(error);
    emit runningChanged(false);
  });
}

BackgroundJob::~BackgroundJob() {
  cancel();
  watcher_.waitForFinished();
}

bool BackgroundJob::start(std::function<void(const JobControl&)> work,
                          std::function<void(const QString&)> done) {
  if (running_) return false;
  control_.cancel_->store(false);
  done_ = std::move(done);
  running_ = true;
  emit runningChanged(true);
  const JobControl control = control_;
  watcher_.setFuture(QtConcurrent::run([work = std::move(work), control]() -> QString {
    try {
      work(control);
    } catch (const std::exception& e) {
      return QString::fromUtf8(e.what());
    }
    return {};
  }));
  return true;
}

void BackgroundJob::cancel() { control_.cancel_->store(true); }

void BackgroundJob::wait() { watcher_.waitForFinished(); }

void showJobOn(const BackgroundJob& job, QProgressBar* progress, QAbstractButton* start, QAbstractButton* cancel) {
  QObject::connect(&job, &BackgroundJob::progressed, progress, [progress](int done, int total, const QString&) {
    progress->setMaximum(total);
    progress->setValue(done);
  });
  QObject::connect(&job, &BackgroundJob::runningChanged, start, [start, cancel](bool running) {
    start->setEnabled(!running);
    cancel->setEnabled(running);
  });
}

}  // namespace needlelab::ui
