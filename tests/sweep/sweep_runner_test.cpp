// Running the cases of a sweep: the same figures on any number of threads, a failing
// case as its error, shards that cut the cases into disjoint slices.

#include "pneumarm/sweep/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/spec/yaml_writer.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

const std::string kSweeps = std::string(PNEUMARM_SOURCE_DIR) + "/config/sweeps/";

TEST(Shard, SlicesAreDisjointAndCoverTheCases) {
  std::vector<int> seen(10, 0);
  for (std::size_t k = 1; k <= 3; ++k) {
    for (const std::size_t i : ShardCases(10, Shard{k, 3})) ++seen.at(i);
  }
  EXPECT_EQ(seen, std::vector<int>(10, 1));
  EXPECT_EQ(ShardCases(10, Shard{2, 3}), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(ShardCases(2, Shard{4, 4}), std::vector<std::size_t>{});
}

// a claiming task walks its own slice first, then the others' from the end
TEST(Shard, ClaimOrderIsTheOwnSliceThenTheRestFromTheEnd) {
  EXPECT_EQ(ClaimOrder(7, Shard{2, 3}), (std::vector<std::size_t>{1, 4, 6, 5, 3, 2, 0}));
  EXPECT_EQ(ClaimOrder(3, Shard{1, 1}), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(ClaimOrder(2, Shard{3, 3}), (std::vector<std::size_t>{1, 0}));
}

TEST(Shard, ParsesKOverN) {
  const Shard s = ParseShard("2/5", "--shard");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  for (const char* bad : {"0/2", "3/2", "a/b", "2", "1/0", "-1/2", "1/2/3"}) {
    try {
      ParseShard(bad, "--shard");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
    }
  }
}

TEST(SweepRunner, SmokeGivesTheSameFiguresOnOneAndTwoThreads) {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  std::vector<std::size_t> all(s.cases.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::size_t calls = 0, last_done = 0;
  const std::vector<CaseResult> one = RunCases(s, all, 1, [&](std::size_t done, std::size_t total,
                                                              std::size_t failed) {
    ++calls;
    EXPECT_EQ(done, last_done + 1);
    EXPECT_EQ(total, 8u);
    EXPECT_EQ(failed, 0u);
    last_done = done;
  });
  EXPECT_EQ(calls, 8u);
  const std::vector<CaseResult> two = RunCases(s, all, 2);
  ASSERT_EQ(one.size(), 8u);
  ASSERT_EQ(two.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    ASSERT_TRUE(one[i].ok) << one[i].error;
    EXPECT_EQ(one[i].index, i);
    EXPECT_EQ(two[i].index, i);
    EXPECT_EQ(one[i].metrics.tracking_max_mm, two[i].metrics.tracking_max_mm);
    EXPECT_EQ(one[i].metrics.steady_state_avg_mm, two[i].metrics.steady_state_avg_mm);
    EXPECT_EQ(one[i].metrics.chattering_v_per_s, two[i].metrics.chattering_v_per_s);
    // a 70 mm move tracked within a few mm, every figure defined
    EXPECT_EQ(one[i].metrics.moves_used, 1u);
    EXPECT_EQ(one[i].metrics.plateaus_used, 1u);
    EXPECT_GT(one[i].metrics.tracking_max_mm, 0.0);
    EXPECT_LT(one[i].metrics.tracking_max_mm, 20.0);
  }
  // a true dead zone of 0.3 V (6 %) left 0.1 V uncompensated by a 0.2 V estimate holds
  // the piston millimetres off; matched (4 %, 0.2 V) it settles within a fraction of one
  EXPECT_GT(one[2].metrics.steady_state_avg_mm, 10.0 * one[0].metrics.steady_state_avg_mm);
  EXPECT_GT(one[2].metrics.steady_state_avg_mm, 1.0);
  EXPECT_LT(one[0].metrics.steady_state_avg_mm, 0.5);
  // the cases differ where their parameters do: each value changes the run
  EXPECT_NE(one[0].metrics.chattering_v_per_s, one[4].metrics.chattering_v_per_s);  // controller
  EXPECT_NE(one[0].metrics.chattering_v_per_s, one[2].metrics.chattering_v_per_s);  // dead zone
  EXPECT_NE(one[0].metrics.chattering_v_per_s, one[1].metrics.chattering_v_per_s);  // estimate
}

// with a claim only the granted cases run, each with the figures it has unclaimed; a
// claim that cannot be made is the run's error
TEST(SweepRunner, OnlyClaimedCasesRun) {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  const std::vector<std::size_t> order{5, 0, 3, 6};
  const std::vector<CaseResult> all = RunCases(s, order, 2);
  std::mutex asked_mutex;
  std::vector<std::size_t> asked;
  const std::vector<CaseResult> claimed =
      RunCases(s, order, 2, {}, [&](std::size_t index) {
        const std::lock_guard<std::mutex> lock(asked_mutex);
        asked.push_back(index);
        return index != 0 && index != 6;
      });
  std::sort(asked.begin(), asked.end());
  EXPECT_EQ(asked, (std::vector<std::size_t>{0, 3, 5, 6}));
  ASSERT_EQ(claimed.size(), 2u);
  EXPECT_EQ(claimed[0].index, 5u);
  EXPECT_EQ(claimed[1].index, 3u);
  EXPECT_EQ(claimed[0].metrics.tracking_max_mm, all[0].metrics.tracking_max_mm);
  EXPECT_EQ(claimed[1].metrics.steady_state_avg_mm, all[2].metrics.steady_state_avg_mm);
  EXPECT_THROW(RunCases(s, order, 2, {}, [](std::size_t) -> bool { throw InputError("no claims"); }),
               InputError);
}

TEST(SweepRunner, AFailingCaseIsItsErrorAndTheOthersRun) {
  const std::filesystem::path file =
      std::filesystem::path(::testing::TempDir()) / "sweep_runner_failing.yaml";
  std::ofstream(file) << "base: " << kSweeps << "smoke_base.yaml\n"
                      << "parameters:\n"
                      // F_s below F_c: a check across keys, made when the case is built
                      << "  - {path: robot.pneumatics.friction.static_n, values: [10, 40]}\n"
                      << "  - {path: duration_s, value: 0.5}\n";
  const SweepSpec s = LoadSweep(file);
  const std::vector<CaseResult> r = RunCases(s, {0, 1}, 2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_FALSE(r[0].ok);
  EXPECT_NE(r[0].error.find("static_n"), std::string::npos) << r[0].error;
  EXPECT_EQ(r[0].error.find('\n'), std::string::npos);
  EXPECT_EQ(r[0].failure, CaseFailure::kInput);  // by the error's type
  EXPECT_TRUE(r[1].ok) << r[1].error;
  EXPECT_EQ(r[1].failure, CaseFailure::kNone);
}

// the metrics' bits: equal figures, an undefined one (NaN) equal to an undefined one
std::vector<std::uint64_t> Bits(const experiment::RunMetrics& m) {
  std::vector<std::uint64_t> bits;
  for (const double v : MetricValues(m)) {
    std::uint64_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    bits.push_back(b);
  }
  return bits;
}

// issue 19: each case of the smoke sweep is `run` of its own spec, bit for bit: the
// case's document and profile written by the one writer into files, loaded and run as
// `pneumarm run` loads and runs a file
TEST(SweepRunner, EveryCaseOfTheSmokeSweepIsARunOfItsOwnSpecBitForBit) {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  std::vector<std::size_t> all(s.cases.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<CaseResult> swept = RunCases(s, all, 2);
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("sweep_runner_own_spec");
  for (std::size_t i = 0; i < all.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    ASSERT_TRUE(swept[i].ok) << swept[i].error;
    const CaseExperiment c = BuildCase(s, i);
    const std::string stem = "case" + std::to_string(i);
    std::ofstream(dir / (stem + "_robot.yaml"))
        << spec::WriteRobotProfile(c.spec.profile, {"smoke case " + std::to_string(i)});
    spec::ExperimentFile document = c.spec.document;
    document.robot = stem + "_robot.yaml";
    std::ofstream(dir / (stem + ".yaml"))
        << spec::WriteYaml(document, {"smoke case " + std::to_string(i)});
    const experiment::ExperimentSpec own = experiment::LoadExperiment(dir / (stem + ".yaml"));
    // the files read back as the case's spec (but for the robot file's name)
    EXPECT_EQ(spec::WriteRobotProfile(own.profile, {}), spec::WriteRobotProfile(c.spec.profile, {}));
    document.robot = c.spec.document.robot;
    spec::ExperimentFile own_document = own.document;
    own_document.robot = c.spec.document.robot;
    EXPECT_EQ(spec::WriteYaml(own_document, {}), spec::WriteYaml(document, {}));
    const sim::ArmModel model = experiment::BuildArmModel(own);
    const experiment::RunMetrics m =
        experiment::ComputeMetrics(experiment::RunExperiment(own, model), own.joint1);
    EXPECT_EQ(Bits(m), Bits(swept[i].metrics));
  }
}

// issue 19: a sweep over robot.belt.model gives each case the figures of a sweep of that
// value alone (the compiled-model cache keyed on the belt: once the rigid case took
// the flexible model's figures)
TEST(SweepRunner, EachBeltModelOfASweepHasTheFiguresOfItsOwnSweep) {
  const auto sweep = [](const std::string& name, const std::string& models) {
    const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / (name + ".yaml");
    // the datasheet belt's mode (156 Hz at the 134 kg pose) at the smoke's 0.45 ms step:
    // omega h = 0.44, resolved
    std::ofstream(file) << "base: " << kSweeps << "smoke_base.yaml\n"
                        << "parameters:\n"
                        << "  - {path: robot.belt.model, values: [" << models << "]}\n"
                        << "  - {path: duration_s, value: 1.5}\n";
    const SweepSpec s = LoadSweep(file);
    std::vector<std::size_t> all(s.cases.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return RunCases(s, all, 2);
  };
  const std::vector<CaseResult> both = sweep("sweep_runner_belts", "flexible, rigid");
  const std::vector<CaseResult> flexible = sweep("sweep_runner_flexible", "flexible");
  const std::vector<CaseResult> rigid = sweep("sweep_runner_rigid", "rigid");
  ASSERT_EQ(both.size(), 2u);
  ASSERT_EQ(flexible.size(), 1u);
  ASSERT_EQ(rigid.size(), 1u);
  for (const CaseResult* r : {&both[0], &both[1], &flexible[0], &rigid[0]}) {
    ASSERT_TRUE(r->ok) << r->error;
  }
  EXPECT_EQ(Bits(both[0].metrics), Bits(flexible[0].metrics));
  EXPECT_EQ(Bits(both[1].metrics), Bits(rigid[0].metrics));
  // and the two models differ (the belt's mode is in the figures)
  EXPECT_NE(both[0].metrics.chattering_v_per_s, both[1].metrics.chattering_v_per_s);
  EXPECT_NE(both[0].spec_hash, both[1].spec_hash);
}

TEST(RunCases, AStopSignalEndsTheSweepWithoutStartingTheCasesLeft) {
  // a stop signal before the cases: none is started (each would build its model only to
  // be stopped in its first period, a thousand of them taking most of a minute)
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  const config::InterruptionScope signals;
  std::raise(SIGTERM);
  ASSERT_EQ(config::ReceivedStopSignal(), SIGTERM);
  std::size_t progress_calls = 0;
  const std::vector<CaseResult> r = RunCases(
      s, {0, 1, 2, 3}, 2, [&](std::size_t, std::size_t, std::size_t) { ++progress_calls; });
  ASSERT_EQ(r.size(), 4u);
  for (const CaseResult& c : r) {
    EXPECT_FALSE(c.ok);
    EXPECT_TRUE(c.error.empty()) << c.error;  // not a case that ran and failed
  }
  EXPECT_EQ(progress_calls, 0u);
}

}  // namespace
}  // namespace pneumarm::sweep
