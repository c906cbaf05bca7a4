// isu allocate (issue 36, docs/allocation.md) against its closed forms and the budget itself: with one
// target and equal weights every term takes an equal share of the target's variance; a term at its
// bound leaves the rest to share what is left; weights scale the shares; the allowable spec put back
// through the budget meets every target, each binding one within 0.1 %; the KKT residuals vanish.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "models/input_error.h"
#include "models/instrument_spec.h"
#include "models/instrument_terms.h"
#include "models/units.h"
#include "navigate/navigation.h"

namespace isu {
namespace {

AllocateOptions for_targets(const std::vector<std::string>& texts) {
  AllocateOptions o;
  for (const auto& t : texts)
    for (auto& x : parse_allocation_targets(t, o.budget.earth.latitude_rad, "target")) o.targets.push_back(x);
  return o;
}

// The budget's own variance shares of (dT·Tᵀ)23, the azimuth, of the allocated spec's case.
std::vector<double> azimuth_shares(const AllocationResult& r, const AllocationTarget& t) {
  BudgetRequest req;
  req.spec = r.spec;
  const BudgetResult b = run_budget_case(req, t.orientation, t.method);
  std::vector<double> shares;
  for (const auto& c : b.one_sigma.contributors)
    if (c.dTTt_23 > 1e-12) shares.push_back(c.dTTt_23);
  return shares;
}

TEST(Allocation, OneTargetAndEqualWeightsGiveEveryTermAnEqualShare) {
  const AllocateOptions o = for_targets({"case1.gyrocompass.azimuth=1mrad"});
  const AllocationResult r = allocate(o);
  const std::vector<double> shares = azimuth_shares(r, o.targets[0]);
  ASSERT_GT(shares.size(), 3u);
  for (double s : shares) EXPECT_NEAR(s, 1.0 / double(shares.size()), 1e-6) << "of " << shares.size();
  EXPECT_TRUE(r.targets[0].binding);
  EXPECT_NEAR(r.targets[0].value_rad, 1e-3, 1e-9);
  EXPECT_LT(r.stationarity, 1e-6);
  EXPECT_LT(r.complementarity, 1e-9);
  EXPECT_LE(r.feasibility, 1e-9);
}

TEST(Allocation, WeightsScaleTheShares) {
  // v_i a_i = w_i tau^2 / sum w: the gyro biases, weighted 3, take three times a share.
  AllocateOptions o = for_targets({"case1.gyrocompass.azimuth=1mrad"});
  o.weights["gyro.bias"] = 3.0;
  const AllocationResult r = allocate(o);
  BudgetRequest req;
  req.spec = r.spec;
  const BudgetResult b = run_budget_case(req, o.targets[0].orientation, o.targets[0].method);
  double bias = 0.0, other = 0.0;
  for (const auto& c : b.one_sigma.contributors) {
    if (c.dTTt_23 <= 1e-12) continue;
    if (std::string(c.name).find(".bias") != std::string::npos && std::string(c.name).rfind("gyro", 0) == 0) bias = c.dTTt_23;
    else other = c.dTTt_23;
  }
  ASSERT_GT(bias, 0.0);
  EXPECT_NEAR(bias / other, 3.0, 1e-5);
}

TEST(Allocation, ATermAtItsBoundLeavesTheRestToShareWhatIsLeft) {
  // The baseline's east gyro bias far below its equal share: held there, the others share the rest.
  AllocateOptions o = for_targets({"case1.gyrocompass.azimuth=1mrad"});
  o.at_most_baseline = true;
  o.budget.spec.one_sigma = o.budget.spec.one_sigma * 1e3;  // room everywhere ...
  o.budget.spec.one_sigma[gyro_index(0, kGyroBias)] = 1e-4 * unit::kDegPerHour;  // ... but here
  const AllocationResult r = allocate(o);
  EXPECT_TRUE(r.terms[std::size_t(gyro_index(0, kGyroBias))].at_bound);
  EXPECT_NEAR(r.terms[std::size_t(gyro_index(0, kGyroBias))].allowed, 1e-4, 1e-12);
  std::vector<double> shares = azimuth_shares(r, o.targets[0]);
  std::sort(shares.begin(), shares.end());
  const double held = shares.front();  // the bounded term's small share
  for (std::size_t i = 1; i < shares.size(); ++i) EXPECT_NEAR(shares[i], (1.0 - held) / double(shares.size() - 1), 1e-6);
}

TEST(Allocation, TheAllowableSpecMeetsEveryTargetThroughTheBudget) {
  AllocateOptions o = for_targets({"all.gyrocompass.azimuth=1mrad", "all.level.up=60arcsec", "case2.gyrocompass.total=2mrad"});
  o.budget.dt_s = 600.0;
  const AllocationResult r = allocate(o);
  EXPECT_LT(r.stationarity, 1e-5);
  // The laboratory's tilt and vibration are allocated too: the budget reads them in r.laboratory.
  int laboratory_terms = 0;
  for (const AllocatedTerm& t : r.terms)
    if (t.name.rfind("laboratory.", 0) == 0) {
      ++laboratory_terms;
      EXPECT_FALSE(t.free) << t.name;
      EXPECT_NE(t.allowed, 1.0) << t.name;
    }
  EXPECT_EQ(laboratory_terms, 2);
  int binding = 0;
  for (const AllocatedTarget& t : r.targets) {
    BudgetRequest req;
    req.spec = r.spec;
    req.spectra = r.laboratory;
    req.dt_s = o.budget.dt_s;
    const BudgetResult b = run_budget_case(req, t.target.orientation, t.target.method);
    const double value = measure_value(*b.combined, t.target.measure);
    EXPECT_LE(value, t.target.target_rad * (1.0 + 1e-3)) << t.target.text << " " << t.target.orientation.name;
    EXPECT_NEAR(value, t.value_rad, 1e-9 * t.target.target_rad) << t.target.text << " " << t.target.orientation.name;
    if (t.binding) {
      ++binding;
      EXPECT_NEAR(value, t.target.target_rad, 1e-3 * t.target.target_rad) << t.target.text;
      EXPECT_GT(t.multiplier, 0.0);
    }
  }
  EXPECT_GE(binding, 1);
}

TEST(Allocation, ANavigationTargetIsMetByIsuNavigateWithTheAllowableSpec) {
  // nav.horizontal@1h=1nmi after gyrocompassing in case 1, with an azimuth target beside it: the spec
  // isu allocate gives navigates to within 1 nmi (the binding target at equality, 0.1 %).
  AllocateOptions o = for_targets({"nav.horizontal@1h=1nmi", "case1.gyrocompass.azimuth=1mrad"});
  ASSERT_EQ(o.targets.size(), 2u);
  EXPECT_TRUE(o.targets[0].navigation);
  const AllocationResult r = allocate(o);
  EXPECT_LT(r.stationarity, 1e-5);
  NavigateOptions nav;
  nav.budget.spec = r.spec;
  nav.duration_s = nav.output_interval_s = 3600.0;
  const double horizontal = run_navigation(nav).points.back().horizontal_m;
  EXPECT_LE(horizontal, 1852.0 * (1.0 + 1e-3));
  EXPECT_NEAR(horizontal, r.targets[0].value_rad, 1e-6 * 1852.0);
  // The navigation target binds (the azimuth one leaves it room): the spec navigates to exactly 1 nmi.
  ASSERT_TRUE(r.targets[0].binding);
  EXPECT_NEAR(horizontal, 1852.0, 1e-3 * 1852.0);
  // Every allowable one-sigma is one a spec may hold (its dimension's range, angles up to 0.1 rad).
  std::string why;
  EXPECT_TRUE(r.spec.IsValid(&why)) << why;
  EXPECT_THROW(parse_allocation_targets("nav.sideways@1h=1nmi", 0.7, "--target"), InputError);
  EXPECT_THROW(parse_allocation_targets("nav.horizontal@1h=1deg", 0.7, "--target"), InputError);
  EXPECT_EQ(parse_allocation_targets("nav.all.all.north@30min=500m", 0.7, "--target").size(), 4u * 3u);
}

TEST(Allocation, ANavigationTargetAloneLeavesWhatTheAlignmentCancelsAtTheBaseline) {
  // At rest the alignment absorbs some sensor errors (the level accelerometers' and the east gyro's
  // biases): the navigation's sensitivity to them is rounding. Alone, the navigation target once pushed
  // those terms to the largest a spec may hold (navigating 5.5e7 m, a spec isu could not read back).
  // They are free now: the allowable spec reads back, navigates to the target, and a free term a
  // hundred times larger does not move the navigation.
  const AllocateOptions o = for_targets({"nav.horizontal@1h=1nmi"});
  const AllocationResult r = allocate(o);
  ASSERT_TRUE(r.targets[0].binding);
  const InstrumentSpec back = parse_instrument_spec(nlohmann::json::parse(spec_to_json(r.spec).dump()), "allocated");
  NavigateOptions nav;
  nav.budget.spec = back;
  nav.duration_s = nav.output_interval_s = 3600.0;
  const double horizontal = run_navigation(nav).points.back().horizontal_m;
  EXPECT_NEAR(horizontal, 1852.0, 1e-3 * 1852.0);
  int free_biases = 0;
  for (const AllocatedTerm& t : r.terms) {
    if (t.free) {
      EXPECT_EQ(t.allowed, t.baseline) << t.name;
    } else if (t.baseline > 0.0) {
      EXPECT_LT(t.allowed / t.baseline, 1e4) << t.name << " allowed " << t.allowed << " " << t.unit;
    }
    if (!t.free || t.name.find(".bias") == std::string::npos || t.baseline <= 0.0) continue;
    ++free_biases;
    const int i = int(&t - r.terms.data());
    NavigateOptions moved = nav;
    moved.budget.spec.one_sigma[i] *= 100.0;
    EXPECT_NEAR(run_navigation(moved).points.back().horizontal_m, horizontal, 1e-6 * horizontal) << t.name;
  }
  EXPECT_GE(free_biases, 3);
}

TEST(Allocation, ATermAtWhatTechnologyReachesLeavesTheRestToShareWhatIsLeft) {
  // One target, equal weights: the gyros' biases may not go below 0.01 deg/h, more than their equal
  // share; they sit there and the others share the rest, a_i v_i = (tau^2 - sum_b a_b lo_b^2) / (n - 3).
  const AllocateOptions free = for_targets({"case1.gyrocompass.azimuth=1mrad"});
  const std::vector<double> equal = azimuth_shares(allocate(free), free.targets[0]);
  AllocateOptions o = free;
  o.at_least = {parse_at_least("gyro.bias=0.01deg/h", "--at-least")};
  EXPECT_NEAR(o.at_least["gyro.bias"], 0.01 * unit::kDeg / 3600.0, 1e-18);
  const AllocationResult r = allocate(o);
  EXPECT_TRUE(r.targets[0].binding);
  EXPECT_LT(r.stationarity, 1e-6);
  BudgetRequest req;
  req.spec = r.spec;
  const BudgetResult b = run_budget_case(req, o.targets[0].orientation, o.targets[0].method);
  double held = 0.0;
  int n_held = 0, n_rest = 0;
  std::vector<double> rest;
  for (const auto& c : b.one_sigma.contributors) {
    if (c.dTTt_23 <= 1e-12) continue;
    const std::string name(c.name);
    if (name.rfind("gyro", 0) == 0 && name.find(".bias") != std::string::npos) {
      held += c.dTTt_23;
      ++n_held;
    } else {
      rest.push_back(c.dTTt_23);
      ++n_rest;
    }
  }
  ASSERT_GT(n_held, 0);
  ASSERT_EQ(std::size_t(n_held + n_rest), equal.size());
  EXPECT_GT(held / n_held, 1.0 / double(equal.size()));  // more than an equal share
  for (double x : rest) EXPECT_NEAR(x, (1.0 - held) / double(n_rest), 1e-6);
  for (const AllocatedTerm& t : r.terms)
    if (t.name.rfind("gyro", 0) == 0 && t.name.find(".bias") != std::string::npos && !t.free) {
      EXPECT_TRUE(t.at_least) << t.name;
      EXPECT_NEAR(t.allowed, 0.01, 1e-9) << t.name;
    }
  // Technology that cannot meet the target is refused, naming the target and the floor.
  o.at_least = {parse_at_least("gyro.bias=1deg/h", "--at-least")};
  EXPECT_THROW(allocate(o), AllocationFloorError);
  EXPECT_THROW(parse_at_least("gyro.bias=1arcsec", "--at-least"), InputError);
  EXPECT_THROW(parse_at_least("gyro.sideways=1deg/h", "--at-least"), InputError);
}

TEST(Allocation, AWorstCaseTargetSharesItsBoundSumEquallyAndTheBudgetMeetsIt) {
  // The azimuth's worst case is linear in the one-sigmas (sum_i 3 |J_i| sigma_i): with equal weights
  // each term takes an equal share of the bound sum, and the budget's worst case of the allowable spec
  // is the target. Beside a one-sigma target on another case, both kinds at once.
  const AllocateOptions o = for_targets({"case2.gyrocompass.azimuth.worst=3mrad", "case1.gyrocompass.up=100arcsec"});
  ASSERT_TRUE(o.targets[0].worst_case);
  ASSERT_FALSE(o.targets[1].worst_case);
  const AllocationResult r = allocate(o);
  EXPECT_LT(r.stationarity, 1e-5);
  EXPECT_LE(r.feasibility, 1e-9);
  BudgetRequest req;
  req.spec = r.spec;
  const BudgetResult b = run_budget_case(req, o.targets[0].orientation, o.targets[0].method);
  EXPECT_NEAR(measure_value(b.worst_case, ErrorMeasure::kAzimuth), r.targets[0].value_rad, 1e-9 * 3e-3);
  EXPECT_LE(measure_value(b.worst_case, ErrorMeasure::kAzimuth), 3e-3 * (1.0 + 1e-3));
  const BudgetResult b1 = run_budget_case(req, o.targets[1].orientation, o.targets[1].method);
  EXPECT_NEAR(measure_value(b1.one_sigma, ErrorMeasure::kUp), r.targets[1].value_rad, 1e-9 * r.targets[1].value_rad);
  // Alone, the worst-case target's bound-sum shares are equal.
  const AllocationResult alone = allocate(for_targets({"case2.gyrocompass.azimuth.worst=3mrad"}));
  BudgetRequest req2;
  req2.spec = alone.spec;
  const BudgetResult b2 = run_budget_case(req2, o.targets[0].orientation, o.targets[0].method);
  std::vector<double> shares;
  for (const auto& c : b2.worst_case.contributors)
    if (c.dTTt_23 > 1e-12) shares.push_back(c.dTTt_23);
  ASSERT_GT(shares.size(), 3u);
  for (double s : shares) EXPECT_NEAR(s, 1.0 / double(shares.size()), 1e-5) << shares.size();
  EXPECT_NEAR(measure_value(b2.worst_case, ErrorMeasure::kAzimuth), 3e-3, 3e-6);
}

TEST(Allocation, ATargetBelowWhatNoTermLowersIsRefusedNamingIt) {
  // The source's spec has no noise terms: its gyros' Table A-1 noise is kept, and 0.1 arcsec is below it.
  AllocateOptions o = for_targets({"case1.gyrocompass.azimuth=0.1arcsec"});
  o.budget.dt_s = 60.0;
  try {
    allocate(o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("case1.gyrocompass.azimuth=0.1arcsec"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("floor"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_allocation_targets("case1.azimuth=1mrad", 0.7, "--target"), InputError);
  EXPECT_THROW(parse_allocation_targets("case9.level.up=1arcsec", 0.7, "--target"), InputError);
}

}  // namespace
}  // namespace isu
