#include "calibration/tableless_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "models/version.h"

namespace isu {
namespace {

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

nlohmann::json mat(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) j.push_back(vec(m.row(i).transpose()));
  return j;
}

}  // namespace

nlohmann::json triad_to_json(const TriadCalibration& t) {
  return {{"bias", vec(t.bias)}, {"bias_unit", t.bias_unit}, {"matrix", mat(t.matrix)}, {"matrix_unit", t.matrix_unit}, {"frame", t.frame},
          {"rule", "physical = matrix (raw - bias)"}};
}

nlohmann::json tableless_to_json(const ImuLog& log, const TablelessOptions& o, const TablelessResult& r) {
  nlohmann::json j;
  j["schema"] = "isu.calibration/1";
  j["isu_version"] = isu_version();
  j["method"] = "without a rate table: static intervals fit to the gravity magnitude (accelerometers) and the rotations between "
                "them to the gravity directions (gyros), Tedaldi, Pretto and Menegatti, ICRA 2014";
  j["log"] = {{"source", log.source},
              {"samples", log.size()},
              {"duration_s", log.t_s.back() - log.t_s.front()},
              {"sample_time_s", log.sample_time_s()},
              {"gyro_unit", log.gyro_unit},
              {"accelerometer_unit", log.accel_unit}};
  const auto& d = r.detection;
  nlohmann::json intervals = nlohmann::json::array(), rejected = nlohmann::json::array();
  for (const auto& s : d.intervals)
    intervals.push_back({{"t_begin_s", s.t_begin_s}, {"t_end_s", s.t_end_s}, {"samples", s.samples()}, {"accel_mean", vec(s.accel_mean)},
                         {"gyro_mean", vec(s.gyro_mean)}});
  for (const auto& s : d.rejected)
    rejected.push_back({{"t_begin_s", s.t_begin_s}, {"t_end_s", s.t_end_s}, {"samples", s.end - s.begin}, {"reason", s.reason}});
  const auto chosen = [](double found, double given) { return found > 0.0 ? found : given; };
  j["detection"] = {{"window_s", chosen(r.detection_window_s, o.detection.window_s)},
                    {"initial_static_s", chosen(r.detection_initial_rest_s, o.detection.initial_static_s)},
                    {"min_interval_s", chosen(r.detection_min_interval_s, o.detection.min_interval_s)},
                    {"window_chosen", o.automatic_window ? "automatic" : "given"},
                    {"initial_static_chosen", o.automatic_initial_rest ? "automatic" : "given"},
                    {"min_interval_chosen", o.automatic_min_interval ? "automatic: one window" : "given"},
                    {"threshold_multiple", d.multiple},
                    {"threshold_chosen", o.detection.threshold_multiple ? "given" : "automatic: the detection whose accelerometer fit scatters least"},
                    {"initial_variance_norm", d.initial_norm},
                    {"threshold", d.threshold},
                    {"intervals", intervals},
                    {"rejected", rejected}};
  nlohmann::json params = nlohmann::json::array();
  for (const auto* t : {&r.accel, &r.gyro}) {
    const char* triad = t == &r.accel ? "accelerometer" : "gyro";
    for (std::size_t i = 0; i < t->names.size(); ++i)
      params.push_back({{"triad", triad}, {"name", t->names[i]}, {"unit", t->units[i]}, {"estimate", t->estimate[Eigen::Index(i)]},
                        {"one_sigma", t->one_sigma[Eigen::Index(i)]}, {"one_sigma_prior", t->one_sigma_prior[Eigen::Index(i)]},
                        {"one_sigma_fit", t->one_sigma_fit[Eigen::Index(i)]}});
  }
  j["parameters"] = params;
  j["covariance"] = {{"accelerometer", mat(r.accel.covariance)}, {"gyro", mat(r.gyro.covariance)},
                     {"gyro_accelerometer", mat(r.gyro_accel_covariance)},
                     {"sigma_from", sigma_from_name(o.sigma_from)},
                     {"rule", "formed in scaled coordinates (columns equilibrated); prior: the sandwich of the unweighted fit with each "
                              "residual's own noise; fit: (J^T J)^-1 SSR/(n - p); larger: the prior widened by the fit's reduced chi^2 when "
                              "above 1. The gyro bias's from the initial rest"}};
  nlohmann::json noise = nlohmann::json::object(), weak = nlohmann::json::array(), held = nlohmann::json::array();
  for (const auto* t : {&r.accel, &r.gyro}) {
    const char* triad = t == &r.accel ? "accelerometer" : "gyro";
    noise[triad] = {{"prior_residual_one_sigma", t->prior_residual_scale},
                    {"fit_residual_one_sigma", t->residual_scale},
                    {"fit_to_prior_chi2", t->fit_to_prior},
                    {"degrees_of_freedom", t->degrees_of_freedom},
                    {"fit_can_judge_itself", t->can_judge_itself},
                    {"used", t->sigma_rule},
                    {"unit", t == &r.accel ? "m/s^2" : "rad"}};
    for (const auto& w : t->weakly_determined) {
      weak.push_back({{"triad", triad}, {"name", w.name}, {"one_sigma", w.one_sigma}, {"reason", w.reason}, {"would_determine_it", w.remedy}});
      if (!w.coefficient.empty()) weak.back().update({{"coefficient", w.coefficient}, {"design_target", w.design_target}});
    }
    for (const auto& h : t->held_at_prior) {
      // The log's own one-sigma is infinite for a parameter it cannot see: null in JSON.
      const nlohmann::json from_log = std::isfinite(h.one_sigma_from_log) ? nlohmann::json(h.one_sigma_from_log) : nlohmann::json(nullptr);
      held.push_back({{"triad", triad}, {"name", h.name}, {"value", h.value}, {"one_sigma", h.one_sigma}, {"one_sigma_from_log", from_log},
                      {"reason", h.reason}, {"would_determine_it", h.remedy}});
      if (!h.coefficient.empty()) held.back().update({{"coefficient", h.coefficient}, {"design_target", h.design_target}});
    }
  }
  j["noise_scale"] = noise;
  j["weakly_determined"] = weak;
  j["held_at_prior"] = held;
  j["prior_for_unseen"] = o.prior ? nlohmann::json(o.prior->source) : nlohmann::json(nullptr);
  j["notes"] = r.notes;
  nlohmann::json res = nlohmann::json::array();
  for (const auto& e : r.residuals)
    res.push_back({{"interval", e.interval}, {"gravity_before_m_s2", e.gravity_before_m_s2}, {"gravity_after_m_s2", e.gravity_after_m_s2},
                   {"direction_rad", e.direction_rad}, {"noise_m_s2", e.noise_m_s2}});
  j["residuals"] = res;
  j["gravity_magnitude"] = {{"gravity_m_s2", o.gravity_m_s2},
                            {"rms_before_m_s2", r.gravity_rms_before},
                            {"rms_after_m_s2", r.gravity_rms_after},
                            {"sample_noise_m_s2", r.sample_noise_m_s2},
                            {"before", "the initial guess: each axis's offset and scale from its extremes over the intervals"}};
  j["fit"] = {{"accelerometer", {{"residual_rms_m_s2", r.accel.residual_rms}, {"residual_scale", r.accel.residual_scale}, {"iterations", r.accel.iterations}}},
              {"gyro", {{"residual_rms_rad", r.gyro.residual_rms}, {"residual_scale", r.gyro.residual_scale}, {"iterations", r.gyro.iterations},
                        {"passes_over_the_samples", r.gyro.passes}}}};
  j["triads"] = {{"accelerometer", triad_to_json(r.accel)}, {"gyro", triad_to_json(r.gyro)}};
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace isu
