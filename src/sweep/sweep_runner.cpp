#include "pneumarm/sweep/sweep_runner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "pneumarm/config/interruption.hpp"
#include "pneumarm/config/worker_threads.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/mujoco_messages.hpp"

namespace pneumarm::sweep {
namespace {

// compiled models by CaseExperiment::model_key; a bounded number are kept (sampled
// pneumatic parameters make every case's model its own)
class ModelCache {
 public:
  std::shared_ptr<const sim::ArmModel> Get(const CaseExperiment& c) {
    auto it = models_.find(c.model_key);
    if (it != models_.end()) return it->second;
    if (models_.size() >= kMaxModels) models_.clear();  // running cases keep theirs
    auto model = std::make_shared<const sim::ArmModel>(experiment::BuildArmModel(c.spec));
    models_.emplace(c.model_key, model);
    return model;
  }

 private:
  static constexpr std::size_t kMaxModels = 32;
  std::map<std::string, std::shared_ptr<const sim::ArmModel>> models_;
};

std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

// a case whose spec could not be built: the sweep's hash and the case's values
std::string UnbuiltCaseHash(const SweepSpec& sweep, std::size_t index) {
  std::string text = sweep.hash + "\n";
  for (const std::string& v : sweep.cases.at(index)) text += v + "\n";
  return TextHash(text);
}

// the first metric that is infinite, as an error; "" when none is (an undefined one,
// NaN, is an empty cell, not a failure)
std::string InfiniteMetric(const experiment::RunMetrics& m) {
  const std::vector<double> values = MetricValues(m);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isinf(values[i])) return "metric " + MetricColumns()[i] + " is infinite: not averaged";
  }
  return "";
}

}  // namespace

const std::vector<std::string>& MetricColumns() {
  static const std::vector<std::string> columns = {
      "steady_state_max_mm", "steady_state_avg_mm", "tracking_max_mm",
      "tracking_avg_mm",     "tracking_rms_mm",     "chattering_v_per_s",
      "u_power_share_above_10hz", "u_max_abs_v"};
  return columns;
}

std::vector<double> MetricValues(const experiment::RunMetrics& m) {
  return {m.steady_state_max_mm, m.steady_state_avg_mm, m.tracking_max_mm,
          m.tracking_avg_mm,     m.tracking_rms_mm,     m.chattering_v_per_s,
          m.u_power_share_above_10hz, m.u_max_abs_v};
}

const char* CaseFailureName(CaseFailure failure) {
  switch (failure) {
    case CaseFailure::kNone:
      return "none";
    case CaseFailure::kInput:
      return "input";
    case CaseFailure::kDiverged:
      return "diverged";
    case CaseFailure::kNonFinite:
      return "non_finite";
    case CaseFailure::kInternal:
      return "internal";
  }
  return "internal";
}

bool CaseFailureNamed(const std::string& name, CaseFailure* failure) {
  for (const CaseFailure f : {CaseFailure::kNone, CaseFailure::kInput, CaseFailure::kDiverged,
                              CaseFailure::kNonFinite, CaseFailure::kInternal}) {
    if (name == CaseFailureName(f)) {
      *failure = f;
      return true;
    }
  }
  return false;
}

Shard ParseShard(const std::string& text, const std::string& flag) {
  const std::size_t slash = text.find('/');
  const auto number = [&](const std::string& part, std::size_t& value) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos ||
        part.size() > 9) {
      return false;
    }
    value = std::strtoul(part.c_str(), nullptr, 10);
    return true;
  };
  Shard s;
  if (slash == std::string::npos || !number(text.substr(0, slash), s.index) ||
      !number(text.substr(slash + 1), s.count) || s.count < 1 || s.index < 1 ||
      s.index > s.count) {
    throw InputError(flag + ": expected K/N with 1 <= K <= N, got '" + text + "'");
  }
  return s;
}

std::vector<std::size_t> ShardCases(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> indices;
  for (std::size_t i = shard.index - 1; i < total; i += shard.count) indices.push_back(i);
  return indices;
}

std::vector<std::size_t> ClaimOrder(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> order = ShardCases(total, shard);
  for (std::size_t i = total; i-- > 0;) {
    if (i % shard.count != shard.index - 1) order.push_back(i);
  }
  return order;
}

std::vector<CaseResult> RunCases(const SweepSpec& sweep, const std::vector<std::size_t>& indices,
                                 int jobs, const Progress& progress, const Claim& claim) {
  std::vector<CaseResult> results(indices.size());
  std::vector<char> taken(indices.size(), 1);  // per position: run here (not another's)
  std::atomic<std::size_t> next{0};
  std::mutex build_mutex;  // yaml and MJCF loading, the model cache
  ModelCache cache;
  std::mutex progress_mutex;  // also the first claim error
  std::exception_ptr claim_error;
  std::size_t done = 0;
  std::size_t failed = 0;

  const auto worker = [&] {
    for (std::size_t k = next++; k < indices.size(); k = next++) {
      // a stop signal ends the sweep (the caller refuses it as a whole): the cases left
      // are not started, each would only build its model to be stopped at once
      if (config::ReceivedStopSignal() != 0) return;
      CaseResult& r = results[k];
      r.index = indices[k];
      if (claim) {
        try {
          taken[k] = claim(r.index) ? 1 : 0;
        } catch (...) {
          // the claims cannot be made: no further case starts, the caller gets the error
          const std::lock_guard<std::mutex> lock(progress_mutex);
          if (!claim_error) claim_error = std::current_exception();
          next = indices.size();
          return;
        }
      }
      if (taken[k]) try {
        std::shared_ptr<const sim::ArmModel> model;
        std::unique_ptr<CaseExperiment> c;
        {
          const std::lock_guard<std::mutex> lock(build_mutex);
          c = std::make_unique<CaseExperiment>(BuildCase(sweep, r.index));
          model = cache.Get(*c);
        }
        r.spec_hash = CaseSpecHash(c->spec);
        const std::vector<io::LogRow> rows = experiment::RunExperiment(c->spec, *model);
        r.metrics = experiment::ComputeMetrics(rows, c->spec.joint1);
        r.metrics.segments.clear();  // per-window figures are not part of a sweep's row
        r.error = InfiniteMetric(r.metrics);
        r.failure = r.error.empty() ? CaseFailure::kNone : CaseFailure::kNonFinite;
        r.ok = r.error.empty();
      } catch (const sim::UnstableSimulation& e) {
        r.failure = CaseFailure::kDiverged;
        r.error = OneLine(e.what());
      } catch (const InputError& e) {
        r.failure = CaseFailure::kInput;
        r.error = OneLine(e.what());
      } catch (const std::exception& e) {
        r.failure = CaseFailure::kInternal;
        r.error = OneLine(std::string("internal error: ") + e.what());
      }
      if (r.spec_hash.empty()) r.spec_hash = UnbuiltCaseHash(sweep, r.index);
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;  // a case another run took counts as done here
        if (taken[k] && !r.ok) ++failed;
        progress(done, indices.size(), failed);
      }
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(static_cast<std::size_t>(config::WorkerThreads(jobs)), indices.size());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (claim_error) std::rethrow_exception(claim_error);
  if (claim) {
    std::vector<CaseResult> ran;
    for (std::size_t k = 0; k < results.size(); ++k) {
      if (taken[k]) ran.push_back(std::move(results[k]));
    }
    return ran;
  }
  return results;
}

}  // namespace pneumarm::sweep
