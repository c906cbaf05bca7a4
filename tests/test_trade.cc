// isu allocate's trade (issue 36, allocate/trade.h) against a brute-force search and the budget
// itself: every combination judged one by one finds the same cheapest; the cheapest combination's
// spec, with its plan's one-sigmas, meets every target through the budget at its alignment time; a
// combination refused on its hardware is refused by the budget with a perfect calibration too; no
// row beats a row of the front on both cost and floor; the costs add up.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "allocate/trade.h"
#include <nlohmann/json.hpp>

#include "budget/noise_budget.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

// Two gyro triads, two accelerometer triads (the source's, and one three times better at three
// times the price), two laboratories (the source's pier, and an ideal one at a price).
TradeOptions small_trade(const std::vector<std::string>& targets) {
  TradeOptions o;
  for (const auto& t : targets)
    for (auto& x : parse_allocation_targets(t, o.budget.earth.latitude_rad, "target")) o.targets.push_back(x);
  const InstrumentSpec source = default_instrument_spec();
  InstrumentSpec better = source;
  better.name = "thirty times better";
  better.one_sigma *= 1.0 / 30.0;
  o.catalogue.gyros = {{"source gyros", "", 100.0, source}, {"better gyros", "", 300.0, better}};
  o.catalogue.accelerometers = {{"source accelerometers", "", 50.0, source}, {"better accelerometers", "", 150.0, better}};
  CatalogueLaboratory pier;
  pier.name = "source pier";
  pier.autocollimator_azimuth_rad = pier.autocollimator_zenith_rad = 1.0 * unit::kArcsec;
  CatalogueLaboratory ideal = pier;
  ideal.name = "ideal pier";
  ideal.cost = 1000.0;
  ideal.laboratory.name = "none";
  ideal.laboratory.spectra = laboratory_spectra(nlohmann::json("none"), "none");
  o.catalogue.laboratories = {pier, ideal};
  o.catalogue.calibration_cost_per_hour = 1000.0;
  o.catalogue.alignment_cost_per_hour = 600.0;
  o.catalogue.alignment_times_s = {600.0};
  o.threads = 2;
  return o;
}

const std::vector<std::string> kTargets = {"case1.gyrocompass.azimuth=3mrad", "case1.level.up=25arcsec"};

// The budget's combined one-sigma of a target's measure for `spec` in `lab` over `dt_s`.
double combined(const TradeOptions& o, const InstrumentSpec& spec, const CatalogueLaboratory& lab, const AllocationTarget& t, double dt_s) {
  BudgetRequest req = o.budget;
  req.spec = spec;
  req.spectra = lab.laboratory.spectra;
  req.dt_s = dt_s;
  const BudgetResult r = run_budget_case(req, t.orientation, t.method);
  return measure_value(*r.combined, t.measure);
}

TEST(Trade, ABruteForceSearchFindsTheSameCheapestCombination) {
  const TradeOptions o = small_trade(kTargets);
  const TradeResult r = run_trade(o);
  ASSERT_EQ(r.rows.size(), 8u);
  ASSERT_TRUE(r.best.has_value());
  // Every combination on its own, the cheapest kept.
  double least = INFINITY;
  std::size_t g = 9, a = 9, l = 9;
  for (std::size_t li = 0; li < 2; ++li)
    for (std::size_t gi = 0; gi < 2; ++gi)
      for (std::size_t ai = 0; ai < 2; ++ai) {
        const TradeRow x = trade_combination(o, gi, ai, li, 600.0);
        if (x.feasible && x.total_cost < least) {
          least = x.total_cost;
          g = gi, a = ai, l = li;
        }
      }
  const TradeRow& b = r.rows[*r.best];
  EXPECT_EQ(b.gyro, g);
  EXPECT_EQ(b.accelerometer, a);
  EXPECT_EQ(b.laboratory, l);
  EXPECT_DOUBLE_EQ(b.total_cost, least);
  // Not the first feasible row: the better gyros need no calibration, which pays for their price.
  EXPECT_EQ(b.gyro, 1u);
  EXPECT_EQ(b.laboratory, 1u);
  EXPECT_EQ(b.calibration_time_s, 0.0);
  for (const TradeRow& x : r.rows) {
    if (!x.feasible) continue;
    EXPECT_NEAR(x.total_cost, x.hardware_cost + 1000.0 * x.calibration_time_s / 3600.0 + 600.0 * x.alignment_time_s / 3600.0, 1e-9 * x.total_cost);
    EXPECT_DOUBLE_EQ(x.hardware_cost, o.catalogue.gyros[x.gyro].cost + o.catalogue.accelerometers[x.accelerometer].cost +
                                          o.catalogue.laboratories[x.laboratory].cost);
  }
}

TEST(Trade, TheChosenSpecMeetsEveryTargetThroughTheBudgetAtItsAlignmentTime) {
  const TradeOptions o = small_trade(kTargets);
  const TradeResult r = run_trade(o);
  for (const TradeRow& x : r.rows) {
    if (!x.feasible) continue;
    ASSERT_TRUE(x.spec.has_value());
    const CatalogueLaboratory& lab = o.catalogue.laboratories[x.laboratory];
    bool one_binds_earlier = false;
    for (const AllocationTarget& t : o.targets) {
      EXPECT_LE(combined(o, *x.spec, lab, t, x.alignment_time_s), t.target_rad * (1.0 + 1e-3)) << t.text;
      one_binds_earlier = one_binds_earlier || combined(o, *x.spec, lab, t, 0.95 * x.alignment_time_s) > t.target_rad;
    }
    EXPECT_TRUE(one_binds_earlier) << "the alignment time is the shortest that meets every target";
    if (x.calibration_time_s > 0.0) {
      ASSERT_TRUE(x.plan.has_value());
      EXPECT_GE(int(x.plan->positions.size()), kMinDesignPositions);
      EXPECT_EQ(x.positions, int(x.plan->positions.size()));
    }
  }
}

TEST(Trade, AHardwareRefusalIsTheBudgetsOwnFloorAndSaysWhatWouldMeetIt) {
  const TradeOptions o = small_trade(kTargets);
  const TradeResult r = run_trade(o);
  int refused = 0;
  for (const TradeRow& x : r.rows) {
    if (x.feasible) continue;
    ++refused;
    ASSERT_EQ(x.failed_target, "case1.level.up=25arcsec") << x.reason;
    EXPECT_EQ(x.laboratory, 0u);
    // The budget with a perfect calibration (the autocollimator kept) over the same data time.
    InstrumentSpec perfect = combined_spec(o.catalogue.gyros[x.gyro].spec, o.catalogue.accelerometers[x.accelerometer].spec,
                                           o.catalogue.laboratories[x.laboratory]);
    perfect.one_sigma.setZero();
    const AllocationTarget& t = o.targets[1];
    const double floor = combined(o, perfect, o.catalogue.laboratories[x.laboratory], t, x.data_time_s);
    EXPECT_NEAR(x.floor, floor, 1e-9 * floor);
    EXPECT_GT(floor, t.target_rad);
    // "would need an alignment of at least M min": that alignment meets it, 1 % shorter does not.
    const auto at = x.reason.find("at least ");
    ASSERT_NE(at, std::string::npos) << x.reason;
    const double minutes = std::stod(x.reason.substr(at + 9));
    EXPECT_LE(combined(o, perfect, o.catalogue.laboratories[x.laboratory], t, minutes * 60.0 * 1.001), t.target_rad);
    EXPECT_GT(combined(o, perfect, o.catalogue.laboratories[x.laboratory], t, minutes * 60.0 * 0.99), t.target_rad);
  }
  EXPECT_EQ(refused, 4);
}

TEST(Trade, NoRowBeatsARowOfTheFrontOnBothCostAndFloor) {
  TradeOptions o = small_trade(kTargets);
  o.catalogue.alignment_times_s = {300.0, 600.0, 1200.0};
  const TradeResult r = run_trade(o);
  ASSERT_FALSE(r.pareto.empty());
  EXPECT_EQ(r.pareto.front(), *r.best);
  for (std::size_t p : r.pareto)
    for (const TradeRow& x : r.rows) {
      if (!x.feasible) continue;
      EXPECT_FALSE(x.total_cost < r.rows[p].total_cost && x.binding_floor_ratio < r.rows[p].binding_floor_ratio);
    }
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const TradeRow& x = r.rows[i];
    if (!x.feasible || std::find(r.pareto.begin(), r.pareto.end(), i) != r.pareto.end()) continue;
    bool dominated = false;
    for (std::size_t p : r.pareto)
      dominated = dominated || (r.rows[p].total_cost <= x.total_cost && r.rows[p].binding_floor_ratio <= x.binding_floor_ratio);
    EXPECT_TRUE(dominated) << "row " << i << " is off the front, so a row of the front beats it";
  }
}

TEST(Trade, TheShippedCatalogueReadsAndABadOneIsRefusedNamingTheField) {
  const Catalogue c = load_catalogue(std::string(ISU_SOURCE_DIR) + "/cases/trade/three-by-three-by-two.json");
  EXPECT_EQ(c.gyros.size(), 3u);
  EXPECT_EQ(c.accelerometers.size(), 3u);
  EXPECT_EQ(c.laboratories.size(), 2u);
  EXPECT_EQ(c.laboratories[1].laboratory.name, "file");
  ASSERT_TRUE(c.laboratories[1].table.has_value());
  EXPECT_EQ(c.laboratories[1].table->axes, 2);
  const std::string dir = ::testing::TempDir();
  const std::string good = R"({"schema": "isu.catalogue/1", "gyros": [{"name": "g", "spec": "SPEC", "cost": 7}],
    "accelerometers": [{"name": "a", "spec": "SPEC", "cost": 1}], "laboratories": [{"name": "l", "cost": 0}],
    "cost_per_hour": {"calibration": 1, "alignment": 1}})";
  const std::string spec = std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json";
  auto with = [&](std::string text) {
    for (std::size_t at; (at = text.find("SPEC")) != std::string::npos;) text.replace(at, 4, spec);
    const std::string path = dir + "/catalogue-test.json";
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  };
  EXPECT_NO_THROW(load_catalogue(with(good)));
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"("cost": 7)", R"("cost": -7)"},
      {R"("schema": "isu.catalogue/1")", R"("schema": "isu.catalog/1")"},
      {R"("name": "l", "cost": 0)", R"("name": "l", "cost": 0, "tabel": {})"},
      {R"("calibration": 1)", R"("calibration": "1 EUR")"},
      {R"("laboratories": [{"name": "l", "cost": 0}])", R"("laboratories": [])"},
  };
  const std::vector<std::string> field = {"gyros[0].cost", "schema", "tabel", "cost_per_hour.calibration", "laboratories"};
  for (std::size_t k = 0; k < bad.size(); ++k) {
    std::string text = good;
    const auto at = text.find(bad[k].first);
    ASSERT_NE(at, std::string::npos) << k;
    text.replace(at, bad[k].first.size(), bad[k].second);
    try {
      load_catalogue(with(text));
      ADD_FAILURE() << "accepted: " << bad[k].second;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field[k]), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace isu
