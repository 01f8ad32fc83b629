#include "app/state/weights_worker.h"

#include <algorithm>
#include <chrono>

#include "cagelab/bind.h"

namespace cagelab::app {

bool WeightsWorker::start(BindJob job) {
  task_.take_finished();  // an ended job's results stay for take_results()
  if (task_.busy()) return false;
  current_kind_.store(static_cast<int>(job.kinds.empty() ? CoordKind::None : job.kinds.front()));
  return task_.start([this, job = std::move(job)](const Progress& whole) {
    const double n = static_cast<double>(std::max<size_t>(job.kinds.size(), 1));
    for (size_t i = 0; i < job.kinds.size(); ++i) {
      const CoordKind kind = job.kinds[i];
      current_kind_.store(static_cast<int>(kind));
      BindResult r;
      r.character = job.character;
      r.cage = job.cage;
      r.kind = kind;
      if (task_.cancel_requested()) {
        r.status = Status::error("cancelled");
      } else {
        const auto t0 = std::chrono::steady_clock::now();
        auto binding = std::make_shared<Binding>();
        const Progress progress = [&whole, i, n](double f) {
          return whole((static_cast<double>(i) + std::clamp(f, 0.0, 1.0)) / n);
        };
        try {
          BindOptions options;
          options.threads = job.threads;
          options.params = job.params;
          r.status = cagelab::bind(*job.character, *job.cage, kind, *binding, progress, options);
        } catch (const std::exception& e) {
          r.status = Status::error(std::string("binding failed: ") + e.what());
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (r.status) r.binding = std::move(binding);
      }
      whole(static_cast<double>(i + 1) / n);
      std::lock_guard<std::mutex> lock(mutex_);
      results_.push_back(std::move(r));
    }
    current_kind_.store(static_cast<int>(CoordKind::None));
  });
}

std::vector<BindResult> WeightsWorker::take_results() {
  task_.take_finished();
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<BindResult> out;
  out.swap(results_);
  return out;
}

}  // namespace cagelab::app
