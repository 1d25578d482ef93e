#include "pneumarm/io/rt_stats.hpp"

#include <algorithm>
#include <cmath>

namespace pneumarm::io {
namespace {

// nearest rank: the smallest value with at least q of the samples at or below it
double Percentile(std::vector<double>& sorted_in_place, double q) {
  const std::size_t n = sorted_in_place.size();
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  const std::size_t index = rank == 0 ? 0 : rank - 1;
  std::nth_element(sorted_in_place.begin(), sorted_in_place.begin() + index, sorted_in_place.end());
  return sorted_in_place[index];
}

}  // namespace

JitterStats::JitterStats(std::size_t capacity, double period_us)
    : lateness_us_(capacity, 0.0), period_us_(period_us) {}

void JitterStats::Add(double lateness_us, bool overrun) noexcept {
  if (count_ < lateness_us_.size()) lateness_us_[count_++] = lateness_us;
  max_us_ = std::max(max_us_, lateness_us);
  overruns_ += overrun ? 1 : 0;
  ++total_;
}

JitterSummary JitterStats::Summary() const {
  JitterSummary s;
  s.period_us = period_us_;
  s.overruns = overruns_;
  s.samples = total_;
  s.max_us = max_us_;
  if (count_ == 0) return s;
  std::vector<double> values(lateness_us_.begin(), lateness_us_.begin() + count_);
  s.p50_us = Percentile(values, 0.50);
  s.p99_us = Percentile(values, 0.99);
  return s;
}

}  // namespace pneumarm::io
