#include "caltime/caltime_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "models/instrument_spec.h"
#include "models/spectrum.h"
#include "models/units.h"
#include "models/version.h"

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

std::vector<CaltimeRow> caltime_rows(const CaltimeConditions& c, const CaltimeSpectra& spectra, const std::vector<Sensor>& sensors,
                                     const std::vector<SensorAxis>& axes, const std::vector<BubbleModel>& bubbles,
                                     const std::vector<KernelChoice>& kernels, const std::vector<double>& dt_s,
                                     const std::optional<std::pair<std::string, double>>& target) {
  std::vector<CaltimeRow> rows;
  for (Sensor s : sensors)
    for (SensorAxis a : axes)
      for (BubbleModel b : bubbles) {
        const std::vector<double> allan = allan_deviation_curve(c, spectra, s, a, b, dt_s);  // the same for every kernel
        for (KernelChoice k : kernels) {
          CaltimeRow row{s, a, b, k, caltime_curve(c, spectra, s, a, b, k, dt_s), allan, std::nullopt};
          if (target) row.target = shortest_dt(c, spectra, s, a, b, k, target->first, target->second);
          rows.push_back(std::move(row));
        }
      }
  return rows;
}

nlohmann::json caltime_plan_to_json(const CaltimePlan& plan, KernelChoice kernel) {
  nlohmann::json j = {{"name", plan.name}, {"kernel", kernel_name(kernel)}};
  nlohmann::json positions = nlohmann::json::array();
  for (const auto& p : plan.positions) {
    nlohmann::json pj = {{"name", p.name}, {"sensor", sensor_name(p.sensor)}, {"axis", axis_name(p.axis)},
                         {"bubble", bubble_name(p.bubble)}, {"term", p.term}, {"target", p.target}, {"count", p.count}};
    const nlohmann::json r = target_to_json(p.result);
    for (const char* k : {"dt_quantization_s", "dt_noise_s", "dt_s"}) pj[k] = r[k];
    positions.push_back(pj);
  }
  j["positions"] = positions;
  j["total_s"] = std::isfinite(plan.total_s) ? nlohmann::json(plan.total_s) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json caltime_document(const CaltimeConditions& c, const CaltimeSpectra& spectra, const std::string& spectra_label,
                                const std::vector<CaltimeRow>& rows, const std::optional<nlohmann::json>& plan) {
  nlohmann::json out;
  if (plan) out["plan"] = *plan;
  out["schema"] = "isu.caltime/1";
  out["isu_version"] = isu_version();
  out["inputs"] = {{"spec", spec_to_json(c.spec)},
                   {"spectra", spectra_label},
                   {"sensor_dynamics", spectra.sensor_dynamics},
                   {"latitude_deg", c.earth.latitude_rad / unit::kDeg},
                   {"table_rate_deg_h", c.table_rate_rad_s / unit::kDegPerHour},
                   {"gyro_readout_pulses", c.gyro_readout_pulses},
                   {"accel_readout_pulses", c.accel_readout_pulses},
                   {"report_kernel_level", c.report_level}};
  nlohmann::json curves = nlohmann::json::array();
  for (const auto& row : rows) curves.push_back(caltime_curve_to_json(row.curve, row.allan_deviation, row.target));
  out["curves"] = curves;
  return out;
}

}  // namespace isu
