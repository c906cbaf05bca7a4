#include "calibration/tableless_spec.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "calibration/rotation_preintegration.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr int kAccelParams = 9, kGyroParams = 12, kTriadParams = kAccelParams + kGyroParams;

// The Chart 6-1 terms the triads determine: per accelerometer bias, scale factor, misalignment_1, _2;
// per gyro bias, scale factor, misalignment_S, _O. x: accelerometer 9, gyro 9, gyro bias 3.
// A bias read in counts is taken about its estimate, over the estimate's scale: its nominal is 0
// (the counts' zero is the encoding's, no property of the sensor) and a scale-factor error then
// does not carry the encoding's offset into it (the rate error at zero input is M db, whatever dM).
Eigen::VectorXd map_terms(const Eigen::VectorXd& x, const Eigen::VectorXd& x_hat, bool accel_counts, bool gyro_counts, const Mounting& m) {
  Eigen::VectorXd out(24);
  const Eigen::Matrix3d Qa_hat = accel_triad_matrix(x_hat.data()).inverse();
  const Eigen::Matrix3d Qg_hat = gyro_triad_matrix(x_hat.data() + 9).inverse();
  const Eigen::Matrix3d Qa = accel_triad_matrix(x.data()).inverse();
  const Eigen::Matrix3d Qg = gyro_triad_matrix(x.data() + 9).inverse();
  for (int k = 0; k < 3; ++k) {
    const Vec3 q = Qa.row(k).transpose();
    const AccelAxes& a = m.accel[std::size_t(k)];
    const Vec3 A = q.normalized();
    out[4 * k + 0] = accel_counts ? (x[6 + k] - x_hat[6 + k]) / Qa_hat.row(k).norm() : x[6 + k] / q.norm();  // D0, m/s^2
    out[4 * k + 1] = std::log(q.norm());
    out[4 * k + 2] = A.dot(a.cross1) / A.dot(a.input);
    out[4 * k + 3] = A.dot(a.cross2) / A.dot(a.input);
    const Vec3 r = Qg.row(k).transpose();
    const GyroAxes& g = m.gyro[std::size_t(k)];
    const Vec3 G = r.normalized();
    out[12 + 4 * k + 0] = gyro_counts ? (x[18 + k] - x_hat[18 + k]) / Qg_hat.row(k).norm() : x[18 + k] / r.norm();  // R, rad/s
    out[12 + 4 * k + 1] = std::log(r.norm());
    out[12 + 4 * k + 2] = G.dot(g.spin) / G.dot(g.input);
    out[12 + 4 * k + 3] = G.dot(g.output) / G.dot(g.input);
  }
  return out;
}

std::vector<int> mapped_indices() {
  std::vector<int> idx;
  for (int k = 0; k < 3; ++k)
    for (int t : {kAccelBias, kAccelScaleFactor, kAccelMisalignment1, kAccelMisalignment2}) idx.push_back(accel_index(k, t));
  for (int k = 0; k < 3; ++k)
    for (int t : {kGyroBias, kGyroScaleFactor, kGyroMisalignmentS, kGyroMisalignmentO}) idx.push_back(gyro_index(k, t));
  return idx;
}

}  // namespace

TablelessPrior tableless_prior(const InstrumentSpec& spec, const std::string& source) {
  TablelessPrior p;
  p.source = source;
  const auto sigma = [&](int flat) { return spec.one_sigma[flat]; };
  for (int k = 0; k < 3; ++k) {
    p.accel_bias_m_s2[k] = sigma(accel_index(k, kAccelBias));
    p.accel_scale_relative[k] = sigma(accel_index(k, kAccelScaleFactor));
    p.accel_misalignment_rad[k] = std::max(sigma(accel_index(k, kAccelMisalignment1)), sigma(accel_index(k, kAccelMisalignment2)));
    p.gyro_bias_rad_s[k] = sigma(gyro_index(k, kGyroBias));
    p.gyro_scale_relative[k] = sigma(gyro_index(k, kGyroScaleFactor));
    p.gyro_misalignment_rad[k] = std::max(sigma(gyro_index(k, kGyroMisalignmentS)), sigma(gyro_index(k, kGyroMisalignmentO)));
  }
  if (!along_calibrated_axes(spec.mounting))
    for (Eigen::Vector3d* v : {&p.accel_bias_m_s2, &p.accel_scale_relative, &p.accel_misalignment_rad, &p.gyro_bias_rad_s,
                               &p.gyro_scale_relative, &p.gyro_misalignment_rad})
      v->setConstant(v->maxCoeff());
  return p;
}

bool along_calibrated_axes(const Mounting& m) {
  for (int k = 0; k < 3; ++k)
    if (m.gyro[std::size_t(k)].input.dot(Vec3::Unit(k)) < 0.99 || m.accel[std::size_t(k)].input.dot(Vec3::Unit(k)) < 0.99) return false;
  return true;
}

void check_calibrated_frame_mounting(const Mounting& m, const std::string& prior_field) {
  // The mounting's input axes must lie along the calibrated body axes, instrument k along B_k.
  if (along_calibrated_axes(m)) return;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = Vec3::Unit(k);
    if (m.gyro[std::size_t(k)].input.dot(e) < 0.99 || m.accel[std::size_t(k)].input.dot(e) < 0.99)
      throw InputError(prior_field, "its mounting puts instrument " + std::to_string(k + 1) + "'s input axis off B" + std::to_string(k + 1) +
                                        "; allowed: a spec whose gyro k and accelerometer k have input axes along B_k (the calibrated "
                                        "frame: B1 along the accelerometer x axis)");
  }
}

TriadTerms triad_terms(const TablelessResult& r, const Mounting& m, const std::string& prior_field) {
  check_calibrated_frame_mounting(m, prior_field);
  Eigen::VectorXd x(kTriadParams);
  x << r.accel.estimate, r.gyro.estimate;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(kTriadParams, kTriadParams);
  C.topLeftCorner(kAccelParams, kAccelParams) = r.accel.covariance;
  C.bottomRightCorner(kGyroParams, kGyroParams) = r.gyro.covariance;
  if (r.gyro_accel_covariance.rows() == kGyroParams && r.gyro_accel_covariance.cols() == kAccelParams) {
    C.bottomLeftCorner(kGyroParams, kAccelParams) = r.gyro_accel_covariance;
    C.topRightCorner(kAccelParams, kGyroParams) = r.gyro_accel_covariance.transpose();
  }
  TriadTerms t;
  t.index = mapped_indices();
  const bool ac = r.accel.bias_unit.find("counts") != std::string::npos, gc = r.gyro.bias_unit.find("counts") != std::string::npos;
  t.value = map_terms(x, x, ac, gc, m);
  // Central differences, each step a thousandth of the parameter's own one-sigma (or of its size).
  Eigen::MatrixXd J(t.value.size(), kTriadParams);
  for (int i = 0; i < kTriadParams; ++i) {
    const double sd = std::sqrt(std::max(0.0, C(i, i)));
    const double h = sd > 0.0 ? 1e-3 * sd : 1e-9 * std::max(1.0, std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (map_terms(xp, x, ac, gc, m) - map_terms(xm, x, ac, gc, m)) / (2.0 * h);
  }
  t.covariance = J * C * J.transpose();
  t.jacobian = J;
  return t;
}

void name_design_targets(TablelessResult& r, const Mounting& m, const std::string& prior_field) {
  // Nothing to name is the usual case: the mapping's differences are not worth computing then.
  if (r.accel.weakly_determined.empty() && r.accel.held_at_prior.empty() && r.gyro.weakly_determined.empty() && r.gyro.held_at_prior.empty())
    return;
  const TriadTerms t = triad_terms(r, m, prior_field);
  std::vector<bool> taken(t.index.size(), false);
  for (TriadCalibration* triad : {&r.accel, &r.gyro}) {
    const bool gyro_triad = triad == &r.gyro;
    const int offset = gyro_triad ? kAccelParams : 0;
    const int scale_at = gyro_triad ? 6 : 3;
    const auto is_named = [&](const std::string& name) {
      for (const auto& w : triad->weakly_determined)
        if (w.name == name) return true;
      for (const auto& h : triad->held_at_prior)
        if (h.name == name) return true;
      return false;
    };
    const auto group_of = [](const std::string& name) -> std::string {
      return name[0] == 's' || name[0] == 'k' ? "scale_factor" : name[0] == 'b' ? "bias" : "misalignment";
    };
    // A parameter's one-sigma in its coefficient's SI terms: relative for a scale factor, a raw bias
    // times its axis's scale, an angle as it is.
    const auto si_sigma = [&](std::size_t i) {
      const std::string& name = triad->names[i];
      const double sd = triad->one_sigma[Eigen::Index(i)];
      if (name[0] == 's' || name[0] == 'k') return sd / std::abs(triad->estimate[Eigen::Index(i)]);
      if (name[0] == 'b') return sd * std::abs(triad->estimate[Eigen::Index(scale_at + (name.back() - 'x'))]);
      return sd;
    };
    const auto name_one = [&](const std::string& name, std::string& coefficient, std::string& target) {
      const std::size_t i = std::size_t(std::find(triad->names.begin(), triad->names.end(), name) - triad->names.begin());
      if (i >= triad->names.size() || i >= 9) return;  // the gyro bias (the rest's mean) has no peer of its own kind to fit
      const std::string group = group_of(name);
      // The instrument it belongs to (scale factor and bias: its axis; an angle a_yz, g_zx: the axis of
      // its first letter, whose sensing axis it tilts), and of that instrument's coefficients of its
      // group the one it explains most of, not already named for another parameter.
      const int axis = group == "misalignment" ? name[2] - 'x' : name.back() - 'x';
      const double sd = triad->one_sigma[Eigen::Index(i)];
      std::ptrdiff_t best = -1;
      double best_share = -1.0;
      for (std::size_t j = 0; j < t.index.size(); ++j) {
        const int flat = t.index[j];
        const bool gyro_flat = flat < gyro_index(kInstrumentsPerKind, 0);
        const int instrument = gyro_flat ? flat / kGyroTermCount : (flat - gyro_index(kInstrumentsPerKind, 0)) / kAccelTermCount;
        if (gyro_flat != gyro_triad || instrument != axis || std::string(coefficient_info(flat).group) != group) continue;
        const double part = t.jacobian(Eigen::Index(j), offset + int(i)) * sd;
        const double var = t.covariance(Eigen::Index(j), Eigen::Index(j));
        const double share = (var > 0.0 ? part * part / var : 0.0) - (taken[j] ? 2.0 : 0.0);
        if (share > best_share) best_share = share, best = std::ptrdiff_t(j);
      }
      if (best < 0) return;
      taken[std::size_t(best)] = true;
      const int flat = t.index[std::size_t(best)];
      const TermInfo& info = coefficient_info(flat);
      coefficient = coefficient_name(flat);
      // The target: the median of the one-sigmas the log gave the triad's other parameters of the group.
      std::vector<double> peers;
      for (std::size_t k = 0; k < 9; ++k)
        if (group_of(triad->names[k]) == group && !is_named(triad->names[k])) peers.push_back(si_sigma(k));
      double goal = 0.1 * si_sigma(i);
      if (!peers.empty()) {
        std::sort(peers.begin(), peers.end());
        goal = peers[peers.size() / 2];
      }
      // In the display unit; a relative one in ppm (the unit the --target parser reads).
      const bool relative = std::string(info.display_unit) == "1";
      target = coefficient + "=" + (relative ? format_number(goal * 1e6, 3) + "ppm" : format_number(goal / info.display_unit_si, 3) + info.display_unit);
    };
    for (auto& w : triad->weakly_determined) name_one(w.name, w.coefficient, w.design_target);
    for (auto& h : triad->held_at_prior) name_one(h.name, h.coefficient, h.design_target);
  }
}

InstrumentSpec tableless_calibrated_spec(const TablelessResult& r, const InstrumentSpec& prior, const std::string& source, bool keep_pulse_output,
                                         const std::string& prior_field) {
  InstrumentSpec spec = prior;
  spec.name = "calibrated without a rate table from " + source;
  if (!keep_pulse_output) {
    spec.gyro_pulse_output = spec.accel_pulse_output = false;
    spec.gyro_pulse_weight_rad = kNominalGyroPulseWeightRad;
    spec.accel_pulses_per_s_per_mps2 = kNominalAccelPulsesPerSPerMps2;
    spec.gyro_quantization_pulses = spec.accel_quantization_pulses = 0.0;
  }
  const TriadTerms t = triad_terms(r, prior.mounting, prior_field);
  std::vector<bool> seen(kCoefficientCount, false);
  for (std::size_t j = 0; j < t.index.size(); ++j) {
    const int i = t.index[j];
    seen[std::size_t(i)] = true;
    const TermInfo& info = coefficient_info(i);
    // Scale factors are relative errors about the calibrated value: nominal 0 (and a bias in counts,
    // map_terms).
    spec.nominal[i] = std::string(info.group) == "scale_factor" ? 0.0 : t.value[Eigen::Index(j)];
    spec.one_sigma[i] = std::sqrt(std::max(0.0, t.covariance(Eigen::Index(j), Eigen::Index(j))));
    spec.bound[i] = 0.0;
    spec.bound_given[std::size_t(i)] = false;
  }
  for (int i = 0; i < kCoefficientCount; ++i) spec.held[std::size_t(i)] = !seen[std::size_t(i)];
  std::vector<Correlation> corr;
  for (const auto& c : prior.correlations)
    if (!seen[std::size_t(c.a)] && !seen[std::size_t(c.b)]) corr.push_back(c);
  for (std::size_t a = 0; a < t.index.size(); ++a)
    for (std::size_t b = a + 1; b < t.index.size(); ++b) {
      const double d = std::sqrt(t.covariance(Eigen::Index(a), Eigen::Index(a)) * t.covariance(Eigen::Index(b), Eigen::Index(b)));
      if (!(d > 0.0)) continue;
      const double rho = std::max(-1.0, std::min(1.0, t.covariance(Eigen::Index(a), Eigen::Index(b)) / d));
      if (std::abs(rho) >= 1e-3) corr.push_back({std::min(t.index[a], t.index[b]), std::max(t.index[a], t.index[b]), rho});
    }
  spec.correlations = corr;
  if (std::string why; !spec.IsValid(&why, "the calibrated spec: "))
    throw GeometryError("the calibrated spec is not valid (" + why + "); the log's calibration is too far from the Chart 6-1 models' range");
  return spec;
}

}  // namespace isu
