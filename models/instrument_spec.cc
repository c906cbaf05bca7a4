// The instrument spec as a model: the source's default (Chart 6-10), bounds, covariance.
// The reader is instrument_spec_reader.cc, the writer instrument_spec_writer.cc, the --set
// grammar spec_override.cc.
#include "models/instrument_spec.h"

#include <nlohmann/json.hpp>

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

Eigen::MatrixXd InstrumentSpec::coefficient_covariance() const {
  Eigen::MatrixXd cov = one_sigma.array().square().matrix().asDiagonal();
  for (const auto& c : correlations) {
    cov(c.a, c.b) = cov(c.b, c.a) = c.rho * one_sigma[c.a] * one_sigma[c.b];
  }
  return cov;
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
