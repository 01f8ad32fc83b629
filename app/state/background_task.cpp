#include "app/state/background_task.h"

#include <algorithm>

namespace cagelab::app {

BackgroundTask::~BackgroundTask() {
  cancel();
  wait();
}

bool BackgroundTask::start(std::function<void(const Progress&)> work) {
  if (busy_.load() || thread_.joinable() || finished_) return false;
  cancel_.store(false);
  progress_.store(0.0);
  busy_.store(true);
  thread_ = std::thread([this, work = std::move(work)] {
    const Progress progress = [this](double f) {
      progress_.store(std::clamp(f, 0.0, 1.0));
      return !cancel_.load();
    };
    work(progress);
    progress_.store(1.0);
    busy_.store(false);
  });
  return true;
}

bool BackgroundTask::take_finished() {
  if (thread_.joinable() && !busy_.load()) {
    thread_.join();
    finished_ = true;
  }
  const bool f = finished_;
  finished_ = false;
  return f;
}

void BackgroundTask::wait() {
  if (thread_.joinable()) {
    thread_.join();
    finished_ = true;
  }
}

}  // namespace cagelab::app
