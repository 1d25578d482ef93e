#pragma once
// Timing statistics of the real-time loop: the wake-up lateness of every period
// (jitter, [us]) in a buffer allocated up front, overruns counted, percentiles
// computed once the loop is over.

#include <cstddef>
#include <vector>

namespace pneumarm::io {

// the figures written to DIR/rt.json
struct JitterSummary {
  double period_us = 0.0;
  double p50_us = 0.0;  // median wake-up lateness
  double p99_us = 0.0;
  double max_us = 0.0;
  long overruns = 0;  // periods whose work ended after the next deadline
  long samples = 0;
};

class JitterStats {
 public:
  // room for `capacity` periods of period_us [us] each
  JitterStats(std::size_t capacity, double period_us);

  // one period: its wake-up lateness [us] and whether it overran (no allocation;
  // beyond the capacity only the maximum and the overruns are kept)
  void Add(double lateness_us, bool overrun) noexcept;
  // percentiles by the nearest-rank method over the recorded periods
  JitterSummary Summary() const;

 private:
  std::vector<double> lateness_us_;
  std::size_t count_ = 0;
  double period_us_;
  double max_us_ = 0.0;
  long overruns_ = 0;
  long total_ = 0;
};

}  // namespace pneumarm::io
