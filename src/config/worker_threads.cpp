#include "pneumarm/config/worker_threads.hpp"

#include <algorithm>
#include <thread>

namespace pneumarm::config {

int WorkerThreads(int requested) noexcept {
  if (requested >= 1) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace pneumarm::config
