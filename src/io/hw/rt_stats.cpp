#include "pneumarm/io/hw/rt_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pneumarm/config/atomic_file.hpp"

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
    : periods_(capacity), period_us_(period_us) {}

bool JitterStats::Add(double lateness_us, double done_us) noexcept {
  const bool overrun = done_us > period_us_;
  if (count_ < periods_.size()) periods_[count_++] = {lateness_us, done_us, overrun};
  max_us_ = std::max(max_us_, lateness_us);
  overruns_ += overrun ? 1 : 0;
  ++total_;
  return overrun;
}

JitterSummary JitterStats::Summary() const {
  JitterSummary s;
  s.period_us = period_us_;
  s.overruns = overruns_;
  s.samples = total_;
  s.max_us = max_us_;
  if (count_ == 0) return s;
  std::vector<double> values(count_);
  for (std::size_t k = 0; k < count_; ++k) values[k] = periods_[k].lateness_us;
  s.p50_us = Percentile(values, 0.50);
  s.p99_us = Percentile(values, 0.99);
  return s;
}

std::vector<PeriodTiming> JitterStats::Periods() const {
  return {periods_.begin(), periods_.begin() + static_cast<std::ptrdiff_t>(count_)};
}

void WriteTimingCsv(const std::filesystem::path& file, const std::vector<PeriodTiming>& periods,
                    double period_s) {
  config::AtomicFile out(file);
  out.stream() << "t,lateness_us,done_us,overrun\n";
  char line[96];
  for (std::size_t k = 0; k < periods.size(); ++k) {
    std::snprintf(line, sizeof line, "%.6f,%.3f,%.3f,%d\n", static_cast<double>(k) * period_s,
                  periods[k].lateness_us, periods[k].done_us, periods[k].overran ? 1 : 0);
    out.stream() << line;
  }
  out.Commit();
}

}  // namespace pneumarm::io
