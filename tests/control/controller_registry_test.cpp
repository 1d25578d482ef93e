// The registry's table: every kind has one row, the names are unique and round-trip,
// every law builds from its defaults, the experiment schema offers exactly the table's
// names, every law's Step() allocates nothing, and every law sees the mass the cycle
// scales by the mass-estimate error.

#include "pneumarm/control/controller_registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "../support/allocation_counter.hpp"
#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/control/table2.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/experiment_spec.hpp"
#include "pneumarm/spec/steiner_file.hpp"

namespace {
// keeps the probe allocation observable
void* volatile g_probe = nullptr;

// collects the `controller.type` choice list of the schema
struct ChoiceCollector {
  std::vector<std::string> type_names;
  void Number(const pneumarm::spec::Key&, double&, pneumarm::spec::Follows = {}) {}
  void Integer(const pneumarm::spec::Key&, int&) {}
  void Seed(const pneumarm::spec::Key&, std::uint64_t&) {}
  void Choice(const pneumarm::spec::Key& k, const std::vector<std::string>& names, int&) {
    if (std::string(k.name) == "type") type_names = names;
  }
  void Text(const pneumarm::spec::Key&, std::string&) {}
  void OptionalNumber(const pneumarm::spec::Key&, bool&, double&) {}
  void Raw(const pneumarm::spec::Key&, pneumarm::spec::RawYaml&) {}
  void UsedWhen(bool, const char*) {}
  template <class Body>
  void Section(const pneumarm::spec::SectionKey&, Body&& body) { body(*this); }
  template <class Body>
  void OptionalSection(const pneumarm::spec::SectionKey&, bool&, Body&& body) { body(*this); }
};
}  // namespace

namespace pneumarm::control {
namespace {

TEST(ControllerRegistry, EveryKindHasOneRowAndItsName) {
  const std::vector<ControllerEntry>& table = ControllerTable();
  std::set<std::string> names;
  std::set<int> kinds;
  for (const ControllerEntry& e : table) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_TRUE(kinds.insert(static_cast<int>(e.kind)).second) << e.name;
    EXPECT_EQ(&ControllerEntryOf(e.kind), &e);
    EXPECT_STREQ(ControllerName(e.kind), e.name);
  }
  // the enumeration's last kind is kPlugin: every kind up to it has its row
  EXPECT_EQ(kinds.size(), static_cast<std::size_t>(ControllerKind::kPlugin) + 1);
  for (const char* law : {"pva_ff", "sliding_mode", "pid", "cascade", "plugin"}) {
    EXPECT_EQ(names.count(law), 1u);
  }
}

TEST(ControllerRegistry, TheSchemaOffersExactlyTheTable) {
  ChoiceCollector collector;
  spec::ControllerSettings settings;
  spec::Visit(collector, settings);
  std::vector<std::string> expected;
  for (const ControllerEntry& e : ControllerTable()) expected.emplace_back(e.name);
  EXPECT_EQ(collector.type_names, expected);
}

TEST(ControllerRegistry, EveryLawBuildsAndStepsWithoutAllocating) {
  const Trajectory j1 = Table2Joint1();
  for (const ControllerEntry& e : ControllerTable()) {
    CycleSpec spec;
    spec.controller = e.kind;
    spec.plugin.library = PNEUMARM_EXAMPLE_PLUGIN;  // read by the plugin row only
    spec.pva.differentiator.acceleration_filter = {LowPassOrder::kButterworth2, 25.0};
    std::unique_ptr<Controller> c = MakeController(spec);
    if (e.kind == ControllerKind::kOpenLoop) {
      EXPECT_EQ(c, nullptr);
      continue;
    }
    ASSERT_NE(c, nullptr) << e.name;
    double sink = 0.0;
    const long allocations = pneumarm::testing::AllocationsDuring([&] {
      for (int k = 0; k < 20000; ++k) {
        const double t = k * 1.8e-3;
        const TrajectoryPoint r = j1.Sample(t);
        sink += c->Step({t, r.position - 1e-3, r.position, r.velocity, r.acceleration,
                         130.0 + 40.0 * std::sin(t)});
      }
      c->Reset();
    });
    EXPECT_EQ(allocations, 0) << e.name;
    EXPECT_TRUE(std::isfinite(sink)) << e.name;
    EXPECT_LE(std::abs(sink), 5.0 * 20000) << e.name;
  }
  // the counter works: an allocation is seen
  EXPECT_EQ(pneumarm::testing::AllocationsDuring([] { g_probe = ::operator new(16); }), 1);
  ::operator delete(g_probe);
}

// the mass-estimate error is the cycle's, applied once to the mass it hands every law:
// through a cycle with mass_estimate_scale 1.3 each law of the table commands exactly
// what the same law commands when handed 1.3 times the unscaled cycle's mass; and the
// laws on the mass see it (their commands move with the scale) where those on a fixed
// mass do not (a new law is classified here)
TEST(ControllerRegistry, EveryLawSeesTheMassTheCycleScales) {
  const inertia::SteinerParams steiner = spec::ReadSteinerFile(
      std::string(PNEUMARM_SOURCE_DIR) + "/config/steiner.yaml");
  const std::set<std::string> fixed_mass = {"spva", "sliding_mode", "pid"};
  const double scale = 1.3;
  for (const ControllerEntry& e : ControllerTable()) {
    if (!e.make) continue;
    CycleSpec spec;
    spec.controller = e.kind;
    spec.plugin.library = PNEUMARM_EXAMPLE_PLUGIN;
    spec.joint1 = Table2Joint1();
    const ControlCycle unscaled(spec, steiner);
    spec.mass_estimate_scale = scale;
    ControlCycle scaled(spec, steiner);
    std::unique_ptr<Controller> handed = MakeController(spec);
    std::unique_ptr<Controller> plain = MakeController(spec);
    bool moved = false;
    for (int k = 0; k < 3000; ++k) {
      Sample sample;
      sample.t_s = k * 1.8e-3;
      sample.piston_position_m = spec.joint1.Sample(sample.t_s).position - 2e-3;
      sample.pressure_a_pa = 4e5;
      sample.pressure_b_pa = 3e5;
      sample.q3_m = 0.05 + 0.05 * std::sin(sample.t_s);
      sample.q4_rad = std::sin(0.5 * sample.t_s);
      sample.external_mass_kg = 150.0 + 20.0 * std::sin(sample.t_s);
      Telemetry telemetry;
      const double u = scaled.Step(sample, telemetry);
      ControllerInput in = unscaled.InputFor(sample);
      ASSERT_EQ(scaled.InputFor(sample).mass_kg, scale * in.mass_kg) << e.name;
      const double u_plain = plain->Step(in);
      in.mass_kg *= scale;
      ASSERT_EQ(u, handed->Step(in)) << e.name << ", period " << k;
      moved = moved || u != u_plain;
    }
    EXPECT_EQ(moved, fixed_mass.count(e.name) == 0) << e.name;
  }
  CycleSpec bad;
  for (double s : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    bad.mass_estimate_scale = s;
    EXPECT_THROW(ControlCycle(bad, steiner), InputError) << s;
  }
}

TEST(ControllerRegistry, ResetRepeatsTheSameCommands) {
  for (const ControllerEntry& e : ControllerTable()) {
    if (!e.make) continue;
    CycleSpec spec;
    spec.controller = e.kind;
    spec.plugin.library = PNEUMARM_EXAMPLE_PLUGIN;
    std::unique_ptr<Controller> c = MakeController(spec);
    auto run = [&] {
      double sum = 0.0;
      for (int k = 0; k < 500; ++k) {
        sum += c->Step({k * 1.8e-3, 0.1 + 1e-4 * k, 0.2, 0.0, 0.0, 134.0}) * (k + 1);
      }
      return sum;
    };
    const double first = run();
    c->Reset();
    EXPECT_EQ(run(), first) << e.name;
  }
}

}  // namespace
}  // namespace pneumarm::control
