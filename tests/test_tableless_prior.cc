// A table-less calibration's parameters that the log cannot see (issue 28): refused without a
// prior, held at the prior's nominal with the prior's one-sigma with one, and said so; the others
// fitted again, their covariance carrying the held ones' uncertainty.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration/tableless_calibration.h"
#include "calibration/tableless_spec.h"
#include "cli_run.h"
#include "hand_turned_log.h"
#include "models/input_error.h"
#include "models/instrument_spec.h"

namespace isu {
namespace {

using isu_test::HandTurnedPlan;

// A prior that holds isu_test::tactical_si() (its errors are at most 300 ppm, 400 urad, 3e-3 m/s^2 and
// 8e-6 rad/s): 300 ppm scale factors, 500 urad misalignments, 5e-3 m/s^2 and 1e-5 rad/s biases.
TablelessPrior tactical_prior() {
  TablelessPrior p;
  p.source = "a test prior";
  p.accel_scale_relative.setConstant(3e-4);
  p.gyro_scale_relative.setConstant(3e-4);
  p.accel_misalignment_rad.setConstant(5e-4);
  p.gyro_misalignment_rad.setConstant(5e-4);
  p.accel_bias_m_s2.setConstant(5e-3);
  p.gyro_bias_rad_s.setConstant(1e-5);
  return p;
}

// Turns only about axes in the body x-y plane: the z gyro never turns.
HandTurnedPlan no_turn_about_z() {
  HandTurnedPlan plan;
  plan.turn_plane_normal = Eigen::Vector3d::UnitZ();
  plan.positions = 20;
  return plan;
}

const TriadCalibration::Held* held(const TriadCalibration& t, const std::string& name) {
  for (const auto& h : t.held_at_prior)
    if (h.name == name) return &h;
  return nullptr;
}

// The log as the default --log format reads it: t gx gy gz ax ay az per line.
void write_log(const ImuLog& log, const std::string& path) {
  std::string text;
  char line[256];
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto g = log.gyro.row(Eigen::Index(i)), a = log.accel.row(Eigen::Index(i));
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", log.t_s[i], g[0], g[1], g[2], a[0], a[1], a[2]);
    text += line;
  }
  isu_test::write(path, text);
}

std::size_t index_of(const TriadCalibration& t, const std::string& name) {
  return std::size_t(std::find(t.names.begin(), t.names.end(), name) - t.names.begin());
}

// A noiseless unit whose z gyro reads exactly nothing (no misalignment, bias or earth rate, no turn
// about z): its scale factor and the two angles of its axis move no residual. (A channel that reads
// only round-off is seen, in scaled coordinates, as one that reads a signal in a tiny unit: its
// one-sigma comes out huge, and the next test's path holds it.) Without a prior that is
// refused, naming a parameter and the way out; with one, the three are held at its nominal (0 and 1)
// with its one-sigma and the others come out exact.
TEST(TablelessPrior, WhatTheLogCannotSeeIsRefusedWithoutAPriorAndHeldAtItWithOne) {
  isu_test::HandTurnedUnit unit = isu_test::tactical_si();
  unit.gyro_noise_rad_s = unit.accel_bias_walk = unit.gyro_bias_walk = unit.tremor_rad = unit.tremor_m_s2 = 0.0;
  unit.accel_noise_m_s2 = 1e-7;  // the static detector needs some noise to measure motion against
  for (int i = 0; i < 6; ++i) unit.gyro[std::size_t(i)] = 0.0;
  unit.gyro_bias.setZero();  // so that the z gyro reads exactly 0, and its rest's mean is exactly 0
  HandTurnedPlan plan = no_turn_about_z();
  plan.earth_rate = false;
  std::mt19937_64 rng(31);
  const ImuLog log = isu_test::simulate_hand_turned_log(unit, plan, rng);
  try {
    calibrate_without_table(log, TablelessOptions{});
    ADD_FAILURE() << "a parameter the log cannot see was accepted without a prior";
  } catch (const GeometryError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("g_zy"), std::string::npos) << m;
    EXPECT_NE(m.find("--spec"), std::string::npos) << m;
  }
  TablelessOptions o;
  o.prior = tactical_prior();
  const TablelessResult r = calibrate_without_table(log, o);
  ASSERT_EQ(r.gyro.held_at_prior.size(), 3u);
  for (const auto& [name, value] : {std::pair<const char*, double>{"g_zy", 0.0}, {"g_zx", 0.0}, {"k_z", 1.0}}) {
    const TriadCalibration::Held* h = held(r.gyro, name);
    ASSERT_NE(h, nullptr) << name;
    const std::size_t i = index_of(r.gyro, name);
    EXPECT_EQ(r.gyro.estimate[Eigen::Index(i)], value) << name;
    const double prior_sigma = name[0] == 'k' ? 3e-4 : 5e-4;
    EXPECT_DOUBLE_EQ(r.gyro.one_sigma[Eigen::Index(i)], prior_sigma) << name;
    EXPECT_DOUBLE_EQ(h->one_sigma, prior_sigma) << name;
    EXPECT_TRUE(std::isinf(h->one_sigma_from_log)) << name;
    EXPECT_NE(h->reason.find("cannot see"), std::string::npos) << h->reason;
    EXPECT_NE(h->reason.find("a test prior"), std::string::npos) << h->reason;
    // What would determine it: a turn about z.
    EXPECT_NE(h->remedy.find("about z"), std::string::npos) << h->remedy;
  }
  // The seen gyro parameters are the truth (a noiseless log), the accelerometers untouched.
  for (const char* name : {"g_yz", "g_xz", "g_xy", "g_yx"}) EXPECT_NEAR(r.gyro.estimate[Eigen::Index(index_of(r.gyro, name))], 0.0, 1e-6) << name;
  EXPECT_NEAR(r.gyro.estimate[6], unit.gyro[6], 1e-6);
  EXPECT_NEAR(r.gyro.estimate[7], unit.gyro[7], 1e-6);
  EXPECT_TRUE(r.accel.held_at_prior.empty());
  bool said = false;
  for (const auto& w : r.warnings) said = said || (w.find("gyro k_z") != std::string::npos && w.find("held at the prior") != std::string::npos);
  EXPECT_TRUE(said);
}

// A real-looking log (noise, tremor, the earth rate) without a turn about z: the z gyro's scale
// factor is seen only through noise. Without a prior it is named weakly determined with a one-sigma
// far above the prior's; with a prior that holds the unit it is held there, the others' estimates
// stay within their one-sigmas of the truth, and the calibrated spec's gyro 3 scale factor carries
// the prior's one-sigma.
TEST(TablelessPrior, AParameterSeenWorseThanThePriorIsHeldAtThePrior) {
  const isu_test::HandTurnedUnit unit = isu_test::tactical_si();
  std::mt19937_64 rng(32);
  const ImuLog log = isu_test::simulate_hand_turned_log(unit, no_turn_about_z(), rng);
  const TablelessResult free = calibrate_without_table(log, TablelessOptions{});
  const std::size_t kz = index_of(free.gyro, "k_z");
  EXPECT_GT(free.gyro.one_sigma[Eigen::Index(kz)], 1e-2);
  bool weak = false;
  for (const auto& w : free.gyro.weakly_determined) weak = weak || w.name == "k_z";
  EXPECT_TRUE(weak);
  EXPECT_TRUE(free.gyro.held_at_prior.empty());

  TablelessOptions o;
  o.prior = tactical_prior();
  const TablelessResult r = calibrate_without_table(log, o);
  const TriadCalibration::Held* h = held(r.gyro, "k_z");
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(r.gyro.estimate[Eigen::Index(kz)], 1.0);
  EXPECT_DOUBLE_EQ(r.gyro.one_sigma[Eigen::Index(kz)], 3e-4);
  EXPECT_GT(h->one_sigma_from_log, 1e-2);
  EXPECT_NE(h->reason.find("times the prior's"), std::string::npos) << h->reason;
  for (const auto& w : r.gyro.weakly_determined) EXPECT_NE(w.name, "k_z");
  // Every estimate within 4.5 one-sigmas of the truth (the held ones' uncertainty included).
  for (std::size_t i = 0; i < 9; ++i) {
    const double z = (r.gyro.estimate[Eigen::Index(i)] - unit.gyro[i]) / r.gyro.one_sigma[Eigen::Index(i)];
    EXPECT_LT(std::abs(z), 4.5) << r.gyro.names[i];
  }
  for (std::size_t i = 0; i < 9; ++i) {
    const double z = (r.accel.estimate[Eigen::Index(i)] - unit.accel[i]) / r.accel.one_sigma[Eigen::Index(i)];
    EXPECT_LT(std::abs(z), 4.5) << r.accel.names[i];
  }
  // The covariance stays a covariance.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(r.gyro.covariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-12 * es.eigenvalues().maxCoeff());
  // To the budget: gyro 3's scale factor (ln |r_3|) carries the prior's 300 ppm.
  InstrumentSpec prior = default_instrument_spec();
  const InstrumentSpec spec = tableless_calibrated_spec(r, prior, "test", false);
  EXPECT_NEAR(spec.one_sigma[gyro_index(2, kGyroScaleFactor)], 3e-4, 3e-5);
}

// The prior from a spec: each instrument's one-sigmas for its own axis.
TEST(TablelessPrior, ThePriorIsTheSpecsOneSigmasPerAxis) {
  InstrumentSpec spec = default_instrument_spec();
  spec.one_sigma[gyro_index(2, kGyroScaleFactor)] = 3e-4;
  spec.one_sigma[gyro_index(1, kGyroMisalignmentS)] = 7e-5;
  spec.one_sigma[gyro_index(1, kGyroMisalignmentO)] = 2e-5;
  spec.one_sigma[accel_index(0, kAccelBias)] = 4e-3;
  const TablelessPrior p = tableless_prior(spec, "--spec x.json");
  EXPECT_EQ(p.source, "--spec x.json");
  EXPECT_EQ(p.gyro_scale_relative[2], 3e-4);
  EXPECT_EQ(p.gyro_misalignment_rad[1], 7e-5);
  EXPECT_EQ(p.accel_bias_m_s2[0], 4e-3);
}

// On the command line: --spec holds what the log cannot see, in the table and the JSON.
TEST(TablelessPrior, TheCommandLineHoldsAtTheSpecAndSaysSo) {
  std::mt19937_64 rng(33);
  const ImuLog log = isu_test::simulate_hand_turned_log(isu_test::tactical_si(), no_turn_about_z(), rng);
  const std::string path = isu_test::temp("no_turn_about_z.txt"), cal = isu_test::temp("no_turn_about_z.json");
  write_log(log, path);
  const std::string spec = std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json";
  const auto r = isu_test::run("calibrate --log " + path + " --spec " + spec + " --out " + cal);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("held at prior: gyro k_z"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(isu_test::read(cal));
  EXPECT_EQ(j["prior_for_unseen"], "--spec " + spec);
  bool kz = false;
  for (const auto& h : j["held_at_prior"]) {
    kz = kz || h["name"] == "k_z";
    EXPECT_EQ(h["triad"], "gyro");
    EXPECT_GT(h["one_sigma"].get<double>(), 0.0);
    EXPECT_FALSE(h["would_determine_it"].get<std::string>().empty());
  }
  EXPECT_TRUE(kz) << j["held_at_prior"].dump();
  // Without --spec nothing is held: the weak parameter is named instead.
  const auto w = isu_test::run("calibrate --log " + path + " --out " + cal);
  ASSERT_EQ(w.status, 0) << w.out;
  EXPECT_NE(w.out.find("weakly determined: gyro k_z"), std::string::npos) << w.out;
  EXPECT_TRUE(nlohmann::json::parse(isu_test::read(cal))["held_at_prior"].empty());
}

// What a rate table would have to determine: each weak or held parameter names its own Chart 6-1
// coefficient (the z gyro's scale factor and its two misalignments, each once) at the one-sigma the log
// gave the rest of its kind, and isu design-plan --weak-from designs a plan that meets them.
TEST(TablelessPrior, WeakParametersBecomeDesignPlanTargets) {
  std::mt19937_64 rng(33);
  const ImuLog log = isu_test::simulate_hand_turned_log(isu_test::tactical_si(), no_turn_about_z(), rng);
  TablelessResult r = calibrate_without_table(log, TablelessOptions{});
  name_design_targets(r, default_instrument_spec().mounting);
  std::vector<std::string> coefficients;
  for (const auto& w : r.gyro.weakly_determined) {
    if (w.name == "k_z") {
      EXPECT_EQ(w.coefficient, "gyro3.scale_factor");
      // The median of k_x's and k_y's relative one-sigmas, in ppm.
      std::vector<double> peers = {r.gyro.one_sigma[6] / r.gyro.estimate[6] * 1e6, r.gyro.one_sigma[7] / r.gyro.estimate[7] * 1e6};
      const double target = std::stod(w.design_target.substr(w.design_target.find('=') + 1));
      EXPECT_NEAR(target, std::max(peers[0], peers[1]), 0.01 * target) << w.design_target;
      EXPECT_NE(w.design_target.find("ppm"), std::string::npos) << w.design_target;
    }
    if (w.name == "g_zy" || w.name == "g_zx") {
      EXPECT_EQ(w.coefficient.rfind("gyro3.misalignment_", 0), 0u) << w.coefficient;
    }
    coefficients.push_back(w.coefficient);
  }
  std::sort(coefficients.begin(), coefficients.end());
  EXPECT_EQ(std::adjacent_find(coefficients.begin(), coefficients.end()), coefficients.end()) << "a coefficient named twice";

  const std::string path = isu_test::temp("weak_targets.txt"), cal = isu_test::temp("weak_targets.json");
  write_log(log, path);
  ASSERT_EQ(isu_test::run("calibrate --quiet --log " + path + " --out " + cal).status, 0);
  const std::string plan = isu_test::temp("weak_targets_plan.json");
  const auto d = isu_test::run("design-plan --weak-from " + cal + " --out " + plan);
  ASSERT_EQ(d.status, 0) << d.out;
  for (const char* c : {"gyro3.scale_factor", "gyro3.misalignment_S", "gyro3.misalignment_O"}) EXPECT_NE(d.out.find(c), std::string::npos) << d.out;
  // Not a table-less calibration, and one that names nothing: refused, naming the option.
  const auto bad = isu_test::run("design-plan --weak-from " + plan);
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--weak-from"), std::string::npos) << bad.out;
  auto j = nlohmann::json::parse(isu_test::read(cal));
  j["weakly_determined"] = nlohmann::json::array();
  const std::string none = isu_test::temp("weak_targets_none.json");
  isu_test::write(none, j.dump());
  const auto empty = isu_test::run("design-plan --weak-from " + none);
  EXPECT_EQ(empty.status, 2) << empty.out;
  EXPECT_NE(empty.out.find("names no weakly determined or held parameter"), std::string::npos) << empty.out;
}

}  // namespace
}  // namespace isu
