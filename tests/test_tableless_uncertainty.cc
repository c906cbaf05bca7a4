// Issue 28: the table-less calibration's one-sigmas are claims the data support, on any instrument
// and in any units: per realisation for one fixed instrument (NEES inside its chi^2 band, z-scores of
// unit variance), the same physical answer in counts and in SI, and the parameters a log leaves
// weakly determined named.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "calibration/rotation_preintegration.h"
#include "calibration/tableless_calibration.h"
#include "models/input_error.h"
#include "hand_turned_log.h"

namespace isu {
namespace {

using isu_test::HandTurnedPlan;
using isu_test::HandTurnedUnit;

struct Realisation {
  double nees_accel = 0.0, nees_gyro = 0.0;
  Eigen::VectorXd z_accel, z_gyro;  // (estimate - truth) / one-sigma
  bool ok = false;
};

double nees(const Eigen::VectorXd& e, const Eigen::MatrixXd& C) { return e.dot(C.ldlt().solve(e)); }

Realisation calibrate_one(const HandTurnedUnit& unit, std::uint64_t seed, SigmaFrom from) {
  std::mt19937_64 rng(seed);
  const ImuLog log = isu_test::simulate_hand_turned_log(unit, HandTurnedPlan{}, rng);
  TablelessOptions o;
  o.sigma_from = from;
  Realisation r;
  TablelessResult res;
  try {
    res = calibrate_without_table(log, o);
  } catch (const std::exception& e) {
    std::printf("seed %llu: %s\n", (unsigned long long)seed, e.what());
    return r;
  }
  const Eigen::VectorXd ta = Eigen::Map<const Eigen::VectorXd>(unit.accel.data(), 9);
  const Eigen::VectorXd tg = Eigen::Map<const Eigen::VectorXd>(unit.gyro.data(), 9);
  const Eigen::VectorXd ea = res.accel.estimate - ta, eg = res.gyro.estimate.head(9) - tg;
  r.nees_accel = nees(ea, res.accel.covariance);
  r.nees_gyro = nees(eg, res.gyro.covariance.topLeftCorner(9, 9));
  r.z_accel = ea.cwiseQuotient(res.accel.one_sigma);
  r.z_gyro = eg.cwiseQuotient(res.gyro.one_sigma.head(9));
  r.ok = true;
  return r;
}

std::vector<Realisation> realisations(const HandTurnedUnit& unit, int count, SigmaFrom from) {
  std::vector<Realisation> out = std::vector<Realisation>(std::size_t(count));
  const unsigned threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t k = t; k < out.size(); k += threads) out[k] = calibrate_one(unit, 1000 + k, from);
    });
  for (auto& th : pool) th.join();
  return out;
}

struct Summary {
  int ok = 0;
  double mean_nees[2] = {0, 0}, in_band[2] = {0, 0};
  Eigen::VectorXd z_var[2];
};

// chi^2 with 9 degrees of freedom: its central 95 % lies in [2.70, 19.02].
constexpr double kChi2Low = 2.700, kChi2High = 19.023;

Summary summarise(const std::vector<Realisation>& rs) {
  Summary s;
  s.z_var[0] = s.z_var[1] = Eigen::VectorXd::Zero(9);
  for (const auto& r : rs) {
    if (!r.ok) continue;
    ++s.ok;
    const double n[2] = {r.nees_accel, r.nees_gyro};
    const Eigen::VectorXd* z[2] = {&r.z_accel, &r.z_gyro};
    for (int t = 0; t < 2; ++t) {
      s.mean_nees[t] += n[t];
      s.in_band[t] += n[t] >= kChi2Low && n[t] <= kChi2High;
      s.z_var[t] += z[t]->cwiseAbs2();
    }
  }
  int low[2] = {0, 0}, high[2] = {0, 0};
  for (const auto& r : rs)
    if (r.ok)
      for (int t = 0; t < 2; ++t) {
        const double x = t == 0 ? r.nees_accel : r.nees_gyro;
        low[t] += x < kChi2Low;
        high[t] += x > kChi2High;
      }
  for (int t = 0; t < 2; ++t) {
    std::printf("%s: mean NEES %.2f, below the band %d, above %d of %d; z variances", t == 0 ? "accelerometer" : "gyro",
                s.mean_nees[t] / s.ok, low[t], high[t], s.ok);
    for (int i = 0; i < 9; ++i) std::printf(" %.2f", s.z_var[t][i] / s.ok);
    std::printf("\n");
  }
  for (int t = 0; t < 2; ++t) {
    s.mean_nees[t] /= s.ok;
    s.in_band[t] /= s.ok;
    s.z_var[t] /= s.ok;
  }
  return s;
}

// 200 realisations of one fixed instrument each (a consumer MEMS in 16-bit counts, an Xsens-like unit
// about 32 768 counts, a tactical unit in SI): hand-turned logs with random orientations, holds of
// 2-4 s, tremor, white noise, random-walk biases and the earth rate, each calibrated as a user does
// (the detector's defaults). The one-sigmas a calibration prints (the default, the larger of the two
// noise scales) hold per realisation: each triad's NEES lies in the 95 % chi^2 band about as often
// as it should, its mean is near the 9 parameters, and every parameter's z-scores have a variance
// near 1. (Before, the counts' bias one-sigmas were 1e7 too small: NEES in the millions.)
class TablelessConsistency : public ::testing::TestWithParam<int> {};

TEST_P(TablelessConsistency, EveryRealisationsOneSigmasHoldForOneFixedInstrument) {
  const HandTurnedUnit units[] = {isu_test::consumer_mems_counts(), isu_test::xsens_like_counts(), isu_test::tactical_si()};
  const HandTurnedUnit& unit = units[GetParam()];
#if defined(__SANITIZE_ADDRESS__)
  // Under the sanitizers (scripts/sanitize.sh) the code paths are what is checked, not the statistics,
  // which the regular build's suite holds to their bands: a few realisations, 4 minutes less of CI.
  for (const auto& r : realisations(unit, 6, SigmaFrom::kLarger)) EXPECT_TRUE(r.ok);
  for (const auto& r : realisations(unit, 3, SigmaFrom::kPrior)) EXPECT_TRUE(r.ok);
  GTEST_SKIP() << "statistics checked in the regular build";
#endif
  const Summary s = summarise(realisations(unit, 200, SigmaFrom::kLarger));
  ASSERT_GE(s.ok, 198) << "calibrations failed";
  for (int t = 0; t < 2; ++t) {
    const char* triad = t == 0 ? "accelerometer" : "gyro";
    // The band holds 95 % of a NEES whose covariance is known. The larger noise scale is itself
    // estimated from the fit's few degrees of freedom (about 7 for the accelerometers here), which
    // gives the NEES a heavier tail (an F rather than a chi^2): about 90 % in the band.
    EXPECT_GE(s.in_band[t], 0.85) << triad;
    // Mean NEES of a consistent estimator: 9 +- 3 sqrt(18/200) = 9 +- 0.9; the larger noise scale
    // widens when the fit scatters more, so it may sit lower, not higher.
    EXPECT_LT(s.mean_nees[t], 9.0 + 1.5) << triad;
    EXPECT_GT(s.mean_nees[t], 5.0) << triad;
    for (int i = 0; i < 9; ++i) {
      EXPECT_LT(s.z_var[t][i], 1.5) << triad << " parameter " << i;
      EXPECT_GT(s.z_var[t][i], 0.3) << triad << " parameter " << i;
    }
  }
  // The prior alone (each interval's own scatter) is consistent for the gyros, whose noise the log
  // shows in full; the accelerometers' random-walk bias between intervals only the fit can see.
  const Summary p = summarise(realisations(unit, 100, SigmaFrom::kPrior));
  EXPECT_LT(p.mean_nees[1], 11.0);
  EXPECT_GT(p.mean_nees[1], 6.0);
}

std::string instrument_name(const ::testing::TestParamInfo<int>& p) {
  const char* names[] = {"ConsumerMems16BitCounts", "XsensLike32768Offsets", "TacticalSI"};
  return names[p.param];
}
INSTANTIATE_TEST_SUITE_P(ThreeInstruments, TablelessConsistency, ::testing::Values(0, 1, 2), instrument_name);

// The same log in counts and in physical units (each channel scaled and offset, SI beside 16-bit
// counts): the same physical estimates and one-sigmas, to 1e-6 relative. A common scale per triad
// through the whole pipeline (the detector's variance norm is then the same up to that scale); a
// scale of every channel of its own with the counts' intervals carried over.
TEST(TablelessUncertainty, CountsAndPhysicalUnitsGiveTheSamePhysicalAnswer) {
  std::mt19937_64 rng(77);
  const HandTurnedUnit unit = isu_test::consumer_mems_counts();
  const ImuLog counts = isu_test::simulate_hand_turned_log(unit, HandTurnedPlan{}, rng);
  const TablelessResult rc = calibrate_without_table(counts, TablelessOptions{});
  for (const bool per_channel : {false, true}) {
    const Eigen::Vector3d ca = per_channel ? Eigen::Vector3d(5.98e-4, 6.01e-4, 5.95e-4) : Eigen::Vector3d::Constant(9.80665 / 16384);
    const Eigen::Vector3d cg = per_channel ? Eigen::Vector3d(1.33e-4, 1.34e-4, 1.32e-4) : Eigen::Vector3d::Constant(3.14159265358979 / 180 / 131);
    const Eigen::Vector3d oa(-0.3, 0.7, 19.6), og(0.01, -0.02, 0.03);
    ImuLog si = counts;
    si.accel = (counts.accel * ca.asDiagonal()).rowwise() + oa.transpose();
    si.gyro = (counts.gyro * cg.asDiagonal()).rowwise() + og.transpose();
    si.accel_counts = si.gyro_counts = false;
    si.accel_unit = "m/s^2";
    si.gyro_unit = "rad/s";
    TablelessResult rs;
    if (!per_channel) {
      rs = calibrate_without_table(si, TablelessOptions{});
    } else {
      StaticDetection d = rc.detection;
      for (auto& v : d.intervals) {
        v.accel_mean = ca.cwiseProduct(v.accel_mean) + oa;
        v.gyro_mean = cg.cwiseProduct(v.gyro_mean) + og;
        v.accel_variance = ca.cwiseAbs2().cwiseProduct(v.accel_variance);
        v.gyro_variance = cg.cwiseAbs2().cwiseProduct(v.gyro_variance);
      }
      rs = calibrate_from_intervals(si, d, TablelessOptions{});
    }
    ASSERT_EQ(rs.detection.intervals.size(), rc.detection.intervals.size()) << per_channel;
    // Parameter by parameter: angles as they are, scales over the channel scale, biases through it.
    for (int t = 0; t < 2; ++t) {
      const TriadCalibration& a = t == 0 ? rc.accel : rc.gyro;
      const TriadCalibration& b = t == 0 ? rs.accel : rs.gyro;
      const Eigen::Vector3d& c = t == 0 ? ca : cg;
      const Eigen::Vector3d& off = t == 0 ? oa : og;
      const int scale0 = t == 0 ? 3 : 6, bias0 = t == 0 ? 6 : 9;
      for (int i = 0; i < int(a.names.size()); ++i) {
        double ea = a.estimate[i], sa = a.one_sigma[i];
        if (i >= scale0 && i < scale0 + 3) {
          ea /= c[i - scale0];
          sa /= c[i - scale0];
        } else if (i >= bias0 && i < bias0 + 3) {
          ea = c[i - bias0] * ea + off[i - bias0];
          sa *= c[i - bias0];
        }
        const double tol = 1e-6 * std::max(std::abs(ea), 1e-3 * sa) + 1e-6 * sa;
        EXPECT_NEAR(b.estimate[i], ea, std::max(tol, 1e-6 * sa)) << a.names[std::size_t(i)] << " per channel " << per_channel;
        EXPECT_NEAR(b.one_sigma[i], sa, 1e-6 * sa) << a.names[std::size_t(i)] << " per channel " << per_channel;
      }
    }
  }
}

// The preintegrated rotation against the exact one of a turn about a fixed axis, and its Jacobians
// against central differences of the rotation itself.
TEST(RotationPreintegration, MatchesTheExactTurnAndItsFiniteDifferences) {
  std::mt19937_64 rng(3);
  HandTurnedUnit u = isu_test::tactical_si();
  u.accel_noise_m_s2 = u.gyro_noise_rad_s = u.accel_bias_walk = u.gyro_bias_walk = u.tremor_rad = u.tremor_m_s2 = 0.0;
  HandTurnedPlan plan;
  plan.positions = 2;
  plan.latitude_rad = 0.0;
  const ImuLog log = isu_test::simulate_hand_turned_log(u, plan, rng);
  // The first turn starts after the 35 s rest: from 34.9 s to 37.5 s covers it (turns last at most 2 s).
  const std::size_t b = 3490, e = 3750;
  const PreintegratedRotation r = preintegrate_rotation(u.gyro.data(), log, b, e, u.gyro_bias);
  // Truth: the body's orientation change over [b, e], from the accelerometers' gravity directions it
  // must carry (the earth rate's part removed: latitude 0 leaves a horizontal earth rate of 7e-5 rad/s).
  const Eigen::Vector3d ub = log.accel.row(Eigen::Index(b)).transpose(), ue = log.accel.row(Eigen::Index(e)).transpose();
  const Eigen::Matrix3d Ma = isu_test::accel_matrix(u.accel);
  const Eigen::Vector3d ba(u.accel[6], u.accel[7], u.accel[8]);
  const Eigen::Vector3d gb = (Ma * (ub - ba)).normalized(), ge = (Ma * (ue - ba)).normalized();
  EXPECT_LT((r.R.transpose() * gb - ge).norm(), 3e-4);  // the earth rate over 2.6 s: 1.9e-4 rad at most
  EXPECT_GT(so3_log(r.R).norm(), 0.9);  // a real turn (60 to 160 deg)
  // Jacobians: R(p + h e_i) against R Exp(d_params h e_i).
  for (int i = 0; i < 9; ++i) {
    std::array<double, 9> pp = u.gyro, pm = u.gyro;
    const double h = 1e-6 * std::max(1.0, std::abs(u.gyro[std::size_t(i)]));
    pp[std::size_t(i)] += h;
    pm[std::size_t(i)] -= h;
    const Eigen::Matrix3d Rp = preintegrate_rotation(pp.data(), log, b, e, u.gyro_bias, false).R;
    const Eigen::Matrix3d Rm = preintegrate_rotation(pm.data(), log, b, e, u.gyro_bias, false).R;
    const Eigen::Vector3d fd = so3_log(r.R.transpose() * Rp) / (2.0 * h) - so3_log(r.R.transpose() * Rm) / (2.0 * h);
    EXPECT_LT((fd - r.d_params.col(i)).norm(), 2e-3 * r.d_params.col(i).norm() + 1e-9) << "parameter " << i;
  }
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d bp = u.gyro_bias, bm = u.gyro_bias;
    bp[i] += 1e-6;
    bm[i] -= 1e-6;
    const Eigen::Matrix3d Rp = preintegrate_rotation(u.gyro.data(), log, b, e, bp, false).R;
    const Eigen::Matrix3d Rm = preintegrate_rotation(u.gyro.data(), log, b, e, bm, false).R;
    const Eigen::Vector3d fd = (so3_log(r.R.transpose() * Rp) - so3_log(r.R.transpose() * Rm)) / 2e-6;
    EXPECT_LT((fd - r.d_bias.col(i)).norm(), 2e-3 * r.d_bias.col(i).norm()) << "bias " << i;
  }
  // Backwards in time: the inverse rotation.
  const PreintegratedRotation back = preintegrate_rotation(u.gyro.data(), log, e, b, u.gyro_bias);
  EXPECT_LT((back.R * r.R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
}

// A log whose turns all run near one body axis, from a start with that axis horizontal: the
// accelerometer z axis never sees much of gravity. Its terms are named as weakly determined, with a
// position that would determine them; ten positions leave the fit unable to judge itself, and it says so.
TEST(TablelessUncertainty, WeaklyDeterminedParametersAreNamedWithWhatWouldDetermineThem) {
  std::mt19937_64 rng(11);
  HandTurnedPlan plan;
  plan.preferred_axis = Eigen::Vector3d::UnitZ();
  plan.axis_spread = 0.02;
  plan.start_z_horizontal = true;
  const ImuLog log = isu_test::simulate_hand_turned_log(isu_test::consumer_mems_counts(), plan, rng);
  const TablelessResult r = calibrate_without_table(log, TablelessOptions{});
  ASSERT_FALSE(r.accel.weakly_determined.empty());
  bool z_named = false;
  for (const auto& w : r.accel.weakly_determined) {
    z_named = z_named || w.name.back() == 'z' || w.name == "a_zx" || w.name == "a_zy";
    EXPECT_FALSE(w.reason.empty());
    EXPECT_NE(w.remedy.find("gravity along"), std::string::npos) << w.remedy;
    EXPECT_NE(w.remedy.find("z"), std::string::npos) << w.remedy;  // a position with gravity along the unseen axis
  }
  EXPECT_TRUE(z_named);
  // Ten positions: one degree of freedom for nine accelerometer parameters.
  std::mt19937_64 rng2(12);
  HandTurnedPlan few;
  few.positions = 9;
  const ImuLog short_log = isu_test::simulate_hand_turned_log(isu_test::consumer_mems_counts(), few, rng2);
  const TablelessResult s = calibrate_without_table(short_log, TablelessOptions{});
  EXPECT_FALSE(s.accel.can_judge_itself);
  bool warned = false;
  for (const auto& w : s.warnings) warned = warned || w.find("cannot judge its own scatter") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_NE(s.accel.sigma_rule.find("cannot judge"), std::string::npos);
}

// Physical units that cannot be: counts read as SI, a wrong unit, swapped triads.
TEST(TablelessUncertainty, ImplausibleLogsAreRefusedBeforeTheSolveWithTheFix) {
  std::mt19937_64 rng(21);
  const ImuLog counts = isu_test::simulate_hand_turned_log(isu_test::xsens_like_counts(), HandTurnedPlan{}, rng);
  ImuLog as_si = counts;
  as_si.accel_counts = as_si.gyro_counts = false;
  const auto refused = [](const ImuLog& log, const std::string& words) {
    try {
      calibrate_without_table(log, TablelessOptions{});
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused(as_si, "these look like raw counts: pass --log-format gyro=rate:counts");
  ImuLog gyro_ok = as_si;
  gyro_ok.gyro = (counts.gyro.rowwise() - counts.gyro.row(0)) * 2.1e-4;
  refused(gyro_ok, "accelerometer=acceleration:counts");
  std::mt19937_64 rng2(22);
  ImuLog si = isu_test::simulate_hand_turned_log(isu_test::tactical_si(), HandTurnedPlan{}, rng2);
  ImuLog in_g = si;
  in_g.accel *= 9.80665;  // a log in g read as if it were m/s^2 twice over
  refused(in_g, "check the unit");
  ImuLog swapped = si;
  std::swap(swapped.accel, swapped.gyro);
  refused(swapped, "they look swapped");
  ImuLog counts_swapped = counts;
  std::swap(counts_swapped.accel, counts_swapped.gyro);
  refused(counts_swapped, "they look swapped");
}

}  // namespace
}  // namespace isu
