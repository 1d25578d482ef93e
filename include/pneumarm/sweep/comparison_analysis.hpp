#pragma once
// What a comparison of controllers under uncertainty says (comparison_spec.hpp): per
// controller the distribution of every metric over the sampled rigs (the Table 3
// figures and the chattering; sweep_analysis.hpp's quantiles), and for every ordered
// pair of controllers (A, B) and metric the fraction of rigs where A's value is below
// B's, with its 95 % Wilson score interval (sweep_analysis.hpp's paired comparison:
// the rigs are the same case by case, so the pairs are independent draws of the rig).
// Figures: a box plot per metric (one box per controller) and the tracking error of
// every law on one rig, as the paper's Fig. 9 shows it for the SPVA and the PPVA.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumarm/sweep/comparison_spec.hpp"
#include "pneumarm/sweep/results_table.hpp"
#include "pneumarm/sweep/sweep_analysis.hpp"

namespace pneumarm::sweep {

// one controller's results over the rigs (its sweep's table)
struct ControllerResults {
  std::string label;  // its controller.type
  ResultsTable table;
};

// "A below B" on one metric: `comparison.first_below` of `comparison.pairs` rigs
struct PairwiseFraction {
  std::string first;   // A
  std::string second;  // B
  PairedComparison comparison;
};

struct ComparisonAnalysis {
  std::vector<std::string> labels;            // the controllers, in the file's order
  std::vector<SweepStatistics> statistics;    // per controller
  std::vector<PairwiseFraction> pairwise;     // every ordered pair, A's order outer, per metric
};

// the metrics the box plots and the report show: Table 3's four and the chattering
const std::vector<std::string>& ComparedMetrics();

// the analysis of every controller's table; throws InputError naming the controller
// when a table has no case or the tables are not over the same rigs
ComparisonAnalysis AnalyseComparison(const std::vector<ControllerResults>& results);

// the fraction of (a, b) on `metric`; throws std::out_of_range when there is none
const PairwiseFraction& FractionOf(const ComparisonAnalysis& analysis, const std::string& a,
                                   const std::string& b, const std::string& metric);

// comparison.json: the comparison, per controller its sweep, counts and distributions,
// and the pairwise fractions with their intervals
nlohmann::ordered_json ComparisonJson(const ComparisonSpec& comparison,
                                      const std::vector<ControllerResults>& results,
                                      const ComparisonAnalysis& analysis);

// distributions.csv: controller,metric,count,failed,mean,min,p05,median,p95,max
std::string DistributionsCsv(const ComparisonAnalysis& analysis);

// pairwise.csv: metric,a,b,rigs,a_below_b,fraction,wilson_low95,wilson_high95,median_ratio
std::string PairwiseCsv(const ComparisonAnalysis& analysis);

// comparison.md: the distributions of ComparedMetrics() and the tracking maximum's
// pairwise fractions as Markdown tables
std::string ComparisonMarkdown(const ComparisonAnalysis& analysis);

// box_<metric>.png in `dir` for each of ComparedMetrics(); returns the files
std::vector<std::filesystem::path> WriteBoxPlots(const std::filesystem::path& dir,
                                                 const ComparisonAnalysis& analysis);

// one law's tracking error on the trace rig
struct ErrorTrace {
  std::string label;
  std::vector<double> t_s;
  std::vector<double> e_mm;
};

// `file` (a .png): one panel per law, its tracking error over time, under `title`
void WriteErrorTraces(const std::filesystem::path& file, const std::string& title,
                      const std::vector<ErrorTrace>& traces);

}  // namespace pneumarm::sweep
