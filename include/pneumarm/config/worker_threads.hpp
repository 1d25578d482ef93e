#pragma once
// How many worker threads a parallel command runs on when it is not told: one per core.

namespace pneumarm::config {

// `requested` if it is at least 1, else one per core the machine reports (at least 1):
// the meaning of 0 in every `jobs` / `threads` setting of the library
int WorkerThreads(int requested) noexcept;

}  // namespace pneumarm::config
