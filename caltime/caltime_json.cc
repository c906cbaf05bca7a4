#include "caltime/caltime_json.h"

#include "models/spectrum.h"

namespace isu {
namespace {

nlohmann::json optional_number(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

nlohmann::json errors_json(const std::vector<CoefficientErrors>& v, Sensor sensor) {
  nlohmann::json j;
  std::vector<double> a, b;
  for (const auto& e : v) {
    a.push_back(sensor == Sensor::kGyro ? e.beta1_deg_h : e.beta3);
    b.push_back(sensor == Sensor::kGyro ? e.beta2 : e.beta4_g);
  }
  j[sensor == Sensor::kGyro ? "beta1" : "beta3"] = a;
  j[sensor == Sensor::kGyro ? "beta2" : "beta4"] = b;
  return j;
}

}  // namespace

nlohmann::json target_to_json(const TargetResult& t) {
  return {{"term", t.term},
          {"target", t.target},
          {"dt_quantization_s", optional_number(t.dt_quantization_s)},
          {"dt_noise_s", optional_number(t.dt_noise_s)},
          {"dt_s", optional_number(t.dt_s)}};
}

nlohmann::json caltime_curve_to_json(const CaltimeCurve& curve, const std::vector<double>& allan_deviation,
                                     const std::optional<TargetResult>& target) {
  const Sensor s = curve.sensor;
  nlohmann::json j = {{"sensor", sensor_name(s)}, {"axis", axis_name(curve.axis)}, {"bubble", bubble_name(curve.bubble)},
                      {"kernel", kernel_name(curve.kernel)}, {"dt_s", curve.dt_s}};
  j["quantization"] = errors_json(curve.quantization, s);
  j["noise"] = errors_json(curve.noise, s);
  nlohmann::json contrib = nlohmann::json::array();
  for (const auto& v : curve.contributions) contrib.push_back({{"source", v.source}, {"unit", v.unit}, {"variance", v.variance}});
  j["noise"]["variance_contributions"] = contrib;
  j["variance_contributions"] = contrib;
  j["allan_deviation"] = {{"tau_s", curve.dt_s}, {"value", allan_deviation}, {"unit", s == Sensor::kGyro ? "deg/h" : "g"}};
  j["noise"]["units"] = s == Sensor::kGyro ? nlohmann::json{{"beta1", "deg/h"}, {"beta2", "1"}} : nlohmann::json{{"beta3", "1"}, {"beta4", "g"}};
  if (target) j["target"] = target_to_json(*target);
  return j;
}

}  // namespace isu
