// The instrument spec as a model: the source's default (Chart 6-10), bounds, covariance.
// The reader is instrument_spec_reader.cc, the writer instrument_spec_writer.cc, the --set
// grammar spec_override.cc.
#include "models/instrument_spec.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "models/accelerometer_model.h"
#include "models/datasheet_noise.h"
#include "models/gyro_model.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

const char* kDefaultSpecJson = R"JSON({
  "schema": "isu.instrument/1",
  "name": "Chart 6-10 (ERC one-sigmas), source mounting",
  "comment": "Chart 6-10 of the source. C_IO and Q_IS are left out of the source's numbers and Q_II has no sigma there, so they are zero here.",
  "gyro": {
    "pulse_weight": "12 arcsec/pulse",
    "quantization": "1 pulse",
    "one_sigma": {
      "bias": "0.1 deg/h",
      "scale_factor": "1e-4",
      "unbalance": "0.15 deg/h/g",
      "compliance": "0.04 deg/h/g^2",
      "compliance_IO": "0",
      "dynamic": "0",
      "misalignment": "3e-5 rad"
    }
  },
  "accelerometer": {
    "pulse_weight": "254 pulses/s/g",
    "quantization": "2 pulses",
    "nominal": { "bias": "-0.1 g" },
    "one_sigma": {
      "bias": "6.7e-6 g",
      "scale_factor": "1e-5",
      "second_order": "0.9e-6 g/g^2",
      "third_order": "0.1e-6 g/g^3",
      "misalignment": "1e-5 rad"
    }
  },
  "autocollimator": { "one_sigma": { "azimuth": "0 arcsec", "zenith": "0 arcsec" } },
  "mirrors": { "M1": [1, 0, 0], "M2": [0, 1, 0] }
})JSON";

}  // namespace

double InstrumentSpec::effective_bound(int i) const {
  return bound_given[std::size_t(i)] ? bound[i] : 3.0 * one_sigma[i];
}
double InstrumentSpec::autocollimator_azimuth_bound() const {
  return autocollimator_azimuth_bound_given ? autocollimator_azimuth_bound_rad : 3.0 * autocollimator_azimuth_sigma_rad;
}
double InstrumentSpec::autocollimator_zenith_bound() const {
  return autocollimator_zenith_bound_given ? autocollimator_zenith_bound_rad : 3.0 * autocollimator_zenith_sigma_rad;
}

std::vector<std::string> InstrumentSpec::held_names() const {
  std::vector<std::string> out;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (held[std::size_t(i)]) out.push_back(coefficient_name(i));
  return out;
}

bool InstrumentSpec::has_instrument_noise(InstrumentKind kind) const {
  const int first = kind == InstrumentKind::kGyro ? 0 : 3;
  for (int k = first; k < first + 3; ++k)
    if (has_noise(noise[std::size_t(k)])) return true;
  return false;
}
bool InstrumentSpec::has_instrument_noise() const {
  return has_instrument_noise(InstrumentKind::kGyro) || has_instrument_noise(InstrumentKind::kAccelerometer);
}

Spectrum InstrumentSpec::instrument_noise(int sensor) const {
  const std::string label = (sensor < 3 ? "gyro" : "accelerometer") + std::to_string(sensor % 3 + 1) + " noise (datasheet)";
  return spectrum_from_datasheet(noise[std::size_t(sensor)], label);
}

Eigen::MatrixXd InstrumentSpec::coefficient_covariance() const {
  Eigen::MatrixXd cov = one_sigma.array().square().matrix().asDiagonal();
  for (const auto& c : correlations) {
    cov(c.a, c.b) = cov(c.b, c.a) = c.rho * one_sigma[c.a] * one_sigma[c.b];
  }
  return cov;
}

void check_correlations(const std::vector<Correlation>& correlations, const std::string& field) {
  std::vector<int> involved;
  for (std::size_t i = 0; i < correlations.size(); ++i) {
    const auto& c = correlations[i];
    const std::string at = field + "[" + std::to_string(i) + "]";
    if (!(std::abs(c.rho) <= 1.0) || c.a == c.b)
      throw InputError(at, "rho " + format_number(c.rho) + " between " + coefficient_name(c.a) + " and " + coefficient_name(c.b) +
                               "; allowed: -1 to 1, between two different coefficients");
    for (std::size_t k = 0; k < i; ++k) {
      const auto& d = correlations[k];
      if ((d.a == c.a && d.b == c.b) || (d.a == c.b && d.b == c.a))
        throw InputError(at, coefficient_name(c.a) + " and " + coefficient_name(c.b) + " are also correlated by [" + std::to_string(k) +
                                 "]; allowed: each pair once");
    }
    for (int idx : {c.a, c.b})
      if (std::find(involved.begin(), involved.end(), idx) == involved.end()) involved.push_back(idx);
  }
  if (involved.empty()) return;
  const int n = int(involved.size());
  auto pos = [&](int idx) { return int(std::find(involved.begin(), involved.end(), idx) - involved.begin()); };
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n);
  for (const auto& c : correlations) R(pos(c.a), pos(c.b)) = R(pos(c.b), pos(c.a)) = c.rho;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(R);
  const double smallest = eig.eigenvalues().minCoeff();
  if (smallest >= -1e-9) return;
  // The coefficients that carry the negative direction, largest weight first, for the message.
  const Eigen::VectorXd v = eig.eigenvectors().col(0);
  std::vector<int> order(std::size_t(n), 0);
  for (int i = 0; i < n; ++i) order[std::size_t(i)] = i;
  std::sort(order.begin(), order.end(), [&](int x, int y) { return std::abs(v[x]) > std::abs(v[y]); });
  std::string names;
  for (int i = 0; i < std::min(n, 4); ++i) names += (i ? ", " : "") + coefficient_name(involved[std::size_t(order[std::size_t(i)])]);
  throw InputError(field, "the correlations do not form a correlation matrix: it has the negative eigenvalue " + format_number(smallest, 3) +
                              " (among " + names + "); allowed: correlations that some random quantities could have "
                              "(a positive semi-definite matrix with a unit diagonal)");
}

bool InstrumentSpec::IsValid(std::string* why, const std::string& label) const {
  try {
    for (int c = 0; c < kCoefficientCount; ++c) {
      const Dimension d = coefficient_info(c).dimension;
      const double limit = max_quantity_magnitude_si(d);
      const std::string at = join_field(label, coefficient_name(c));
      for (const auto& [what, v] : {std::pair<const char*, double>{"nominal", nominal[c]}, {"one_sigma", one_sigma[c]}, {"bound", bound[c]}}) {
        if (!(std::abs(v) <= limit))
          throw InputError(at + "." + what, format_si(v, d) + "; allowed: a magnitude up to " + format_si(limit, d));
        if (v < 0.0 && what[0] != 'n') throw InputError(at + "." + what, format_si(v, d) + "; allowed: zero or more");
        // A misalignment is a small angle of the input axis toward its neighbours (G = normalise(I +
        // m_S S + m_O O)); a larger turn is a mounting, and 1 rad on every gyro made two axes coincide.
        if (std::string_view(coefficient_info(c).group) == "misalignment" && std::abs(v) > kMaxMisalignmentRad)
          throw InputError(at + "." + what, format_si(v, d) + "; allowed: a misalignment up to " + format_si(kMaxMisalignmentRad, d) +
                                                " (about 5.7 deg; a larger turn is given as the instrument's mounting)");
      }
    }
    validate(mounting, label);
    // The input axes as misaligned by their nominals must still span space, as the mounting's do.
    Mat3 G, A;
    for (int k = 0; k < 3; ++k) {
      G.row(k) = gyro_input_axis<double>(mounting.gyro[std::size_t(k)], nominal.segment<kGyroTermCount>(gyro_index(k, 0))).transpose();
      A.row(k) = accel_input_axis<double>(mounting.accel[std::size_t(k)], nominal.segment<kAccelTermCount>(accel_index(k, 0))).transpose();
    }
    for (const auto& [what, m] : {std::pair<const char*, const Mat3*>{"gyro", &G}, {"accelerometer", &A}})
      if (!(std::abs(m->determinant()) >= 1e-3))
        throw InputError(join_field(label, std::string(what) + ".nominal"),
                         std::string("with their nominal misalignments the three ") + what + " input axes are (nearly) coplanar: det = " +
                             format_number(m->determinant(), 3) + "; allowed: |det| >= 1e-3");
    check_correlations(correlations, join_field(label, "correlations"));
    // The noise terms: each within its dimension's range, the corners in order, a quantization with its sample time.
    for (int k = 0; k < 6; ++k) {
      const bool g = k < 3;
      const DatasheetNoise& n = noise[std::size_t(k)];
      const std::string at = join_field(label, std::string(g ? "gyro" : "accelerometer") + std::to_string(k % 3 + 1) + ".noise");
      const std::pair<const char*, std::pair<double, Dimension>> terms[] = {
          {"random_walk", {n.random_walk, g ? dim::kAngleRandomWalk : dim::kVelocityRandomWalk}},
          {"bias_instability", {n.bias_instability, g ? dim::kAngularRate : dim::kAcceleration}},
          {"rate_random_walk", {n.rate_random_walk, g ? dim::kRateRandomWalk : dim::kAccelRandomWalk}},
          {"quantization", {n.quantization, g ? dim::kAngle : dim::kVelocity}},
          {"sample_time_s", {n.sample_time_s, dim::kTime}},
          {"bias_instability_correlation_time_s", {n.bias_instability_correlation_time_s, dim::kTime}}};
      for (const auto& [what, vd] : terms) {
        const double limit = max_quantity_magnitude_si(vd.second);
        if (!(vd.first >= 0.0 && vd.first <= limit))
          throw InputError(at + "." + what, format_si(vd.first, vd.second) + "; allowed: zero or more, up to " + format_si(limit, vd.second));
      }
      if (!(n.bias_instability_low_corner_hz > 0.0 && n.bias_instability_low_corner_hz < n.bias_instability_corner_hz &&
            n.bias_instability_corner_hz <= 1e9))
        throw InputError(at + ".bias_instability_low_corner_hz", format_number(n.bias_instability_low_corner_hz) + " Hz to " +
                                                                     format_number(n.bias_instability_corner_hz) +
                                                                     " Hz; allowed: 0 < low corner < corner <= 1e9 Hz");
      if (n.quantization > 0.0 && !(n.sample_time_s > 0.0))
        throw InputError(at + ".sample_time_s", "0; allowed: a positive sample time with a quantization noise");
    }
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
  return true;
}

std::vector<std::string> InstrumentSpec::defaulted_bounds() const {
  std::vector<std::string> out;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (!bound_given[std::size_t(i)] && one_sigma[i] > 0.0) out.push_back(coefficient_name(i));
  return out;
}

const std::string& default_instrument_spec_json() {
  static const std::string s = kDefaultSpecJson;
  return s;
}

InstrumentSpec default_instrument_spec() {
  // Parsed once: BudgetRequest, CaltimeConditions and the calibration noise model all start from it.
  static const InstrumentSpec spec =
      parse_instrument_spec(nlohmann::json::parse(default_instrument_spec_json()), "built-in default spec");
  return spec;
}

}  // namespace isu
