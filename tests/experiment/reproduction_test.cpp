// The reproduction on a reduced set of short runs (the full one takes minutes): the
// specs in their files' order, the parallel runs equal to the same runs made one at a
// time, the split into Table 3's runs and the extra ones, and bad input refused.

#include "pneumarm/experiment/reproduction.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/experiment/runner.hpp"

namespace pneumarm::experiment {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(PNEUMARM_SOURCE_DIR) / "config/experiments";
constexpr double kShortDuration_s = 0.5;

const std::vector<std::string> kFiles = {"mass_134_spva.yaml", "mass_134_ppva.yaml",
                                         "variable_ppva_mujoco.yaml"};

TEST(RunReproduction, ParallelRunsEqualTheRunsOneAtATime) {
  ReproductionOptions options;
  options.experiments_dir = testing::ShortExperiments("repro_short", kFiles, kShortDuration_s);
  options.experiment_files = kFiles;
  options.jobs = 2;
  const Reproduction r = RunReproduction(options);
  ASSERT_EQ(r.specs.size(), 3u);
  EXPECT_EQ(r.specs[0].name, "mass_134_spva");
  EXPECT_EQ(r.specs[1].name, "mass_134_ppva");
  EXPECT_EQ(r.specs[2].name, "variable_ppva_mujoco");
  EXPECT_EQ(r.specs[0].duration_s, kShortDuration_s);
  // the two Table 3 runs and the extra one, each in its place
  ASSERT_EQ(r.paper_runs.size(), 2u);
  ASSERT_EQ(r.extra_runs.size(), 1u);
  EXPECT_EQ(r.paper_runs.count({"134", "spva"}), 1u);
  EXPECT_EQ(r.paper_runs.count({"134", "ppva"}), 1u);
  EXPECT_EQ(r.extra_runs.count({"variable", "ppva_mujoco"}), 1u);
  ASSERT_EQ(r.logs.size(), 3u);
  EXPECT_GT(r.wall_time_s, 0.0);
  // threads and a shared model change nothing: each log is the run made alone, exactly
  for (const ExperimentSpec& spec : r.specs) {
    const RunKey key{spec.mass_case, ControllerName(spec.controller)};
    const std::vector<io::LogRow> alone = RunExperiment(spec, BuildArmModel(spec));
    const std::vector<io::LogRow>& log = r.logs.at(key);
    ASSERT_EQ(log.size(), alone.size()) << spec.name;
    for (std::size_t k = 0; k < log.size(); ++k) {
      ASSERT_EQ(io::FormatLogRow(log[k]), io::FormatLogRow(alone[k])) << spec.name << " row " << k;
    }
    const MetricsByRun& metrics = IsPaperRun(key) ? r.paper_runs : r.extra_runs;
    EXPECT_EQ(metrics.at(key).rows, log.size()) << spec.name;
  }
}

// over three seeds: the paper's runs at seeds 1, 2, 3 (the files' 1 and the next two),
// each the run made alone at that seed; the extra run and the logs at the first only
TEST(RunReproduction, ThePapersRunsOverSeedsAreEachTheRunAtItsSeed) {
  ReproductionOptions options;
  options.experiments_dir = testing::ShortExperiments("repro_seeds", kFiles, kShortDuration_s);
  options.experiment_files = kFiles;
  options.jobs = 2;
  options.seeds = 3;
  const Reproduction r = RunReproduction(options);
  ASSERT_EQ(r.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  ASSERT_EQ(r.paper_runs_by_seed.size(), 3u);
  EXPECT_EQ(r.logs.size(), 3u);
  EXPECT_EQ(r.extra_runs.size(), 1u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(r.paper_runs_by_seed[k].size(), 2u);
  ExperimentSpec spec = r.specs[1];  // 134 kg PPVA
  const RunKey key{"134", "ppva"};
  // 0.5 s runs: no move, no plateau of 1 s yet; the valve command's figures are defined
  EXPECT_EQ(r.paper_runs.at(key).chattering_v_per_s,
            r.paper_runs_by_seed[0].at(key).chattering_v_per_s);
  spec.seed = 3;
  const RunMetrics alone = ComputeMetrics(RunExperiment(spec, BuildArmModel(spec)), spec.joint1);
  EXPECT_EQ(r.paper_runs_by_seed[2].at(key).u_max_abs_v, alone.u_max_abs_v);
  EXPECT_EQ(r.paper_runs_by_seed[2].at(key).chattering_v_per_s, alone.chattering_v_per_s);
  // another seed is another noise draw
  EXPECT_NE(r.paper_runs_by_seed[1].at(key).chattering_v_per_s,
            r.paper_runs_by_seed[2].at(key).chattering_v_per_s);
  EXPECT_THROW(NoiseSeeds(0), InputError);
}

TEST(RunReproduction, ABadFileFailsBeforeAnyRun) {
  ReproductionOptions options;
  options.experiments_dir =
      testing::ShortExperiments("repro_bad", {"mass_134_spva.yaml"}, kShortDuration_s);
  std::ofstream(options.experiments_dir / "bad.yaml") << "control_period_s: -1\n";
  options.experiment_files = {"mass_134_spva.yaml", "bad.yaml"};
  EXPECT_THROW(RunReproduction(options), InputError);
  options.experiment_files = {"mass_134_spva.yaml", "missing.yaml"};
  EXPECT_THROW(RunReproduction(options), InputError);
}

TEST(RunReproduction, DefaultsAreTheNineRunsOfThePaper) {
  // the eight of Table 3 and PPVA on MuJoCo's inertia, every file present in config/
  const ReproductionOptions options;
  ASSERT_EQ(options.experiment_files.size(), 9u);
  int paper = 0;
  for (const std::string& f : options.experiment_files) {
    EXPECT_TRUE(std::filesystem::exists(kDir / f)) << f;
    const ExperimentSpec spec = LoadExperiment(kDir / f);
    paper += IsPaperRun({spec.mass_case, ControllerName(spec.controller)}) ? 1 : 0;
  }
  EXPECT_EQ(paper, 8);
}

TEST(WriteReproduction, WritesEveryRunsLogAndTheReports) {
  ReproductionOptions options;
  options.experiments_dir = testing::ShortExperiments("repro_write", kFiles, kShortDuration_s);
  options.experiment_files = kFiles;
  options.jobs = 1;
  const Reproduction r = RunReproduction(options);
  const PaperTable3 paper =
      LoadPaperTable3(std::filesystem::path(PNEUMARM_SOURCE_DIR) / kPaperTable3RelativePath);
  const std::filesystem::path out = std::filesystem::path(::testing::TempDir()) / "repro_out";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  WriteReproduction(out, r, paper);
  for (const ExperimentSpec& spec : r.specs) {
    const RunKey key{spec.mass_case, ControllerName(spec.controller)};
    const std::vector<io::LogRow> back = io::ReadLogCsv(out / "runs" / spec.name / "log.csv");
    ASSERT_EQ(back.size(), r.logs.at(key).size()) << spec.name;
    EXPECT_EQ(io::FormatLogRow(back.back()), io::FormatLogRow(r.logs.at(key).back())) << spec.name;
    EXPECT_TRUE(std::filesystem::exists(out / "runs" / spec.name / "metrics.json"));
  }
  for (const char* f : {"table3.csv", "table3.json", "table3_seeds.csv", "table3_seeds.json",
                        "extra_runs.json", "report.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
}

// experiment::Reproduce: every check before any run; a refusal leaves no folder
TEST(Reproduce, AFurtherOutputIsCheckedBeforeAnyRunAndARefusalLeavesNoFolder) {
  ReproduceRequest request;
  request.options.experiments_dir =
      testing::ShortExperiments("reproduce_refused", kFiles, kShortDuration_s);
  request.options.experiment_files = kFiles;
  bool written = false;
  request.outputs.push_back(
      {[](const std::filesystem::path&) { throw InputError("--extra: refused"); },
       [&written](const std::filesystem::path&, const Reproduction&) { written = true; }});
  // a further output needs the folder
  try {
    Reproduce(request);
    ADD_FAILURE() << "accepted a further output without a folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out: "), std::string::npos) << e.what();
  }
  const std::filesystem::path out = testing::FreshTempDir("reproduce_refused_out") / "result";
  request.out = out;
  EXPECT_THROW(Reproduce(request), InputError);
  EXPECT_FALSE(written);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(testing::Listing(out.parent_path()).empty());
}

TEST(Reproduce, TheFolderHoldsTheRunsTheReportAndTheFurtherOutputs) {
  ReproduceRequest request;
  request.options.experiments_dir =
      testing::ShortExperiments("reproduce_written", kFiles, kShortDuration_s);
  request.options.experiment_files = kFiles;
  request.options.jobs = 2;
  const std::filesystem::path out = testing::FreshTempDir("reproduce_written_out") / "result";
  request.out = out;
  std::filesystem::path checked;
  request.outputs.push_back(
      {[&checked](const std::filesystem::path& dir) {
         checked = dir;
         // the folder is staged before any run: only the marker is in it
         EXPECT_EQ(testing::Listing(dir), std::vector<std::string>{".pneumarm-output"});
       },
       [](const std::filesystem::path& dir, const Reproduction& r) {
         std::ofstream(dir / "extra.txt") << r.logs.size() << "\n";
       }});
  const ReproduceResult r = Reproduce(request);
  EXPECT_NE(checked, out);  // the staging folder, renamed when complete
  EXPECT_EQ(testing::ReadText(out / "extra.txt"), "3\n");
  EXPECT_EQ(r.report, FormatTable3Report(r.nominal.paper_runs, r.paper));
  EXPECT_EQ(testing::ReadText(out / "report.txt"), r.report);
  EXPECT_FALSE(r.rig);
  EXPECT_FALSE(std::filesystem::exists(out / "rig"));
  // without a folder nothing is written, and the runs are the same
  request.out.reset();
  request.outputs.clear();
  request.options.jobs = 1;
  const ReproduceResult again = Reproduce(request);
  EXPECT_EQ(again.report, r.report);
  EXPECT_EQ(io::FormatLogRow(again.nominal.logs.at({"134", "spva"}).back()),
            io::FormatLogRow(r.nominal.logs.at({"134", "spva"}).back()));
}

}  // namespace
}  // namespace pneumarm::experiment
