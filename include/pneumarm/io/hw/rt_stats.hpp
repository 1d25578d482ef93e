#pragma once
// Timing statistics of the real-time loop: the wake-up lateness of every period
// (jitter, [us]) and whether it overran, in buffers allocated up front; percentiles
// computed once the loop is over; the per-period record as DIR/timing.csv.

#include <cstddef>
#include <filesystem>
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

// one period of the loop
struct PeriodTiming {
  double lateness_us = 0.0;  // wake-up after the period's deadline [us]
  double done_us = 0.0;      // end of its work (the command written) after the deadline [us]
  bool overran = false;      // its work ended after the next deadline: done_us > period
};

class JitterStats {
 public:
  // room for `capacity` periods of period_us [us] each
  JitterStats(std::size_t capacity, double period_us);

  // one period: its wake-up lateness and the end of its work after its deadline [us];
  // returns whether it overran (done_us beyond the period). No allocation; beyond the
  // capacity only the maximum and the overruns are kept
  bool Add(double lateness_us, double done_us) noexcept;
  // percentiles by the nearest-rank method over the recorded periods
  JitterSummary Summary() const;
  // the recorded periods (at most the capacity), in order; allocates: after the loop
  std::vector<PeriodTiming> Periods() const;

 private:
  std::vector<PeriodTiming> periods_;  // the first count_ are recorded
  std::size_t count_ = 0;
  double period_us_;
  double max_us_ = 0.0;
  long overruns_ = 0;
  long total_ = 0;
};

// writes `periods` to `file` atomically: a header `t,lateness_us,done_us,overrun`, then
// one row per period k (t = k * period_s [s], wake-up lateness and end of the work after
// the deadline [us], overrun 0 or 1); throws InputError if it cannot
void WriteTimingCsv(const std::filesystem::path& file, const std::vector<PeriodTiming>& periods,
                    double period_s);

}  // namespace pneumarm::io
