#pragma once
// One piece of long work on its own thread, with a progress fraction and Cancel: what the viewer's
// background jobs (cage generation) share. The work gets a Progress that records the fraction and
// returns false once cancel() was called; the UI thread polls take_finished() every frame.
#include <atomic>
#include <functional>
#include <thread>

#include "cagelab/progress.h"

namespace cagelab::app {

class BackgroundTask {
 public:
  BackgroundTask() = default;
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;
  ~BackgroundTask();  ///< cancels a running job and waits for it

  /// Runs work(progress) on a new thread; false (and nothing happens) while a job runs or its end has
  /// not been taken yet. What the work writes is safe to read after take_finished() or wait().
  bool start(std::function<void(const Progress&)> work);
  bool busy() const { return busy_.load(); }
  /// Fraction done, in [0, 1].
  double progress() const { return progress_.load(); }
  /// Asks the running job to stop soon (its Progress returns false from now on).
  void cancel() { cancel_.store(true); }
  bool cancel_requested() const { return cancel_.load(); }
  /// True once for each job that has ended (joins its thread); call from the UI thread.
  bool take_finished();
  /// Blocks until the running job (if any) has ended; take_finished() then returns true once.
  void wait();

 private:
  std::thread thread_;
  std::atomic<bool> busy_{false};
  std::atomic<bool> cancel_{false};
  std::atomic<double> progress_{0.0};
  bool finished_ = false;  ///< a joined job whose end has not been taken (UI thread only)
};

}  // namespace cagelab::app
