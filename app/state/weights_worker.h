#pragma once
// Compute Weights in the background: one std::thread runs bind() for one or more coordinate kinds,
// reports progress through atomics and can be cancelled; the UI thread collects the results.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cagelab/coord_types.h"
#include "cagelab/mesh.h"
#include "cagelab/status.h"

namespace cagelab {
class Binding;
}

namespace cagelab::app {

struct BindJob {
  std::shared_ptr<const Mesh> character;
  std::shared_ptr<const Mesh> cage;
  std::vector<CoordKind> kinds;  ///< computed in this order
  int threads = 0;               ///< worker threads of bind(); 0 = all hardware threads
  CoordParams params;           ///< the parameters of the types that take them
};

struct BindResult {
  std::shared_ptr<const Mesh> character;
  std::shared_ptr<const Mesh> cage;
  CoordKind kind = CoordKind::None;
  std::shared_ptr<const Binding> binding;  ///< null on failure or cancel
  Status status;
  double seconds = 0.0;
};

class WeightsWorker {
 public:
  WeightsWorker() = default;
  WeightsWorker(const WeightsWorker&) = delete;
  WeightsWorker& operator=(const WeightsWorker&) = delete;
  ~WeightsWorker();  ///< cancels a running job and waits for it

  /// Starts a job; false (and nothing happens) while another one runs.
  bool start(BindJob job);
  bool busy() const { return busy_.load(); }
  /// Fraction of the whole job done, in [0, 1].
  double progress() const { return progress_.load(); }
  /// The kind being computed now (None when idle).
  CoordKind current_kind() const { return static_cast<CoordKind>(current_kind_.load()); }
  /// Asks the running job to stop soon; its remaining kinds are reported as cancelled.
  void cancel() { cancel_.store(true); }
  /// Results finished since the last call, in completion order (call from the UI thread).
  std::vector<BindResult> take_results();
  /// Blocks until the running job (if any) has finished.
  void wait();

 private:
  void join_if_done();
  std::thread thread_;
  std::atomic<bool> busy_{false};
  std::atomic<bool> cancel_{false};
  std::atomic<double> progress_{0.0};
  std::atomic<int> current_kind_{0};
  std::mutex mutex_;
  std::vector<BindResult> results_;
};

}  // namespace cagelab::app
