#include "app/state/weights_worker.h"

#include <algorithm>
#include <chrono>

#include "app/state/coords_compute.h"

namespace cagelab::app {

WeightsWorker::~WeightsWorker() {
  cancel();
  wait();
}

bool WeightsWorker::start(BindJob job) {
  join_if_done();
  if (busy_.load() || thread_.joinable()) return false;
  cancel_.store(false);
  progress_.store(0.0);
  busy_.store(true);
  current_kind_.store(static_cast<int>(job.kinds.empty() ? CoordKind::None : job.kinds.front()));
  thread_ = std::thread([this, job = std::move(job)] {
    const double n = static_cast<double>(std::max<size_t>(job.kinds.size(), 1));
    for (size_t i = 0; i < job.kinds.size(); ++i) {
      const CoordKind kind = job.kinds[i];
      current_kind_.store(static_cast<int>(kind));
      BindResult r;
      r.character = job.character;
      r.cage = job.cage;
      r.kind = kind;
      if (cancel_.load()) {
        r.status = Status::error("cancelled");
      } else {
        const auto t0 = std::chrono::steady_clock::now();
        auto binding = std::make_shared<Binding>();
        const Progress progress = [this, i, n](double f) {
          progress_.store((static_cast<double>(i) + std::clamp(f, 0.0, 1.0)) / n);
          return !cancel_.load();
        };
        try {
          BindOptions options;
          options.threads = job.threads;
          options.params = job.params;
          r.status = compute_binding(*job.character, *job.cage, kind, *binding, progress, options);
        } catch (const std::exception& e) {
          r.status = Status::error(std::string("binding failed: ") + e.what());
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (r.status) r.binding = std::move(binding);
      }
      progress_.store(static_cast<double>(i + 1) / n);
      std::lock_guard<std::mutex> lock(mutex_);
      results_.push_back(std::move(r));
    }
    current_kind_.store(static_cast<int>(CoordKind::None));
    busy_.store(false);
  });
  return true;
}

void WeightsWorker::join_if_done() {
  if (thread_.joinable() && !busy_.load()) thread_.join();
}

std::vector<BindResult> WeightsWorker::take_results() {
  join_if_done();
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<BindResult> out;
  out.swap(results_);
  return out;
}

void WeightsWorker::wait() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace cagelab::app
