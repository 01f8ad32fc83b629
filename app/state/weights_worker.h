#pragma once
// Compute Weights in the background: one std::thread runs bind() for one or more coordinate kinds,
// reports progress through atomics and can be cancelled; the UI thread collects the results.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/state/background_task.h"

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
  CoordParams params;            ///< the parameters of the types that take them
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
  /// Starts a job; false (and nothing happens) while another one runs.
  bool start(BindJob job);
  bool busy() const { return task_.busy(); }
  /// Fraction of the whole job done, in [0, 1].
  double progress() const { return task_.progress(); }
  /// The kind being computed now (None when idle).
  CoordKind current_kind() const { return static_cast<CoordKind>(current_kind_.load()); }
  /// Asks the running job to stop soon; its remaining kinds are reported as cancelled.
  void cancel() { task_.cancel(); }
  /// Results finished since the last call, in completion order (call from the UI thread).
  std::vector<BindResult> take_results();
  /// Blocks until the running job (if any) has finished.
  void wait() { task_.wait(); }

 private:
  std::atomic<int> current_kind_{0};
  std::mutex mutex_;
  std::vector<BindResult> results_;
  BackgroundTask task_;  ///< last: cancelled and joined before what its job writes is destroyed
};

}  // namespace cagelab::app
