#include "navigate/navigation_json.h"

#include <nlohmann/json.hpp>

#include "models/units.h"
#include "models/version.h"

namespace isu {

nlohmann::json navigation_to_json(const NavigationResult& r) {
  const NavigateOptions& o = r.options;
  nlohmann::json j;
  j["schema"] = "isu.navigate/1";
  j["isu_version"] = isu_version();
  nlohmann::json in;
  in["spec"] = o.budget.spec.name;
  in["orientation"] = o.orientation.name;
  in["T_earth_from_body"] = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    in["T_earth_from_body"].push_back({o.orientation.T_earth_from_body(i, 0), o.orientation.T_earth_from_body(i, 1),
                                       o.orientation.T_earth_from_body(i, 2)});
  in["method"] = method_name(o.method);
  in["latitude_deg"] = o.budget.earth.latitude_rad / unit::kDeg;
  in["alignment_dt_s"] = o.budget.dt_s ? nlohmann::json(*o.budget.dt_s) : nlohmann::json(nullptr);
  in["initial"] = initial_attitude_name(o.initial);
  in["vertical"] = vertical_channel_name(o.vertical);
  if (o.vertical == VerticalChannel::kDamped) in["vertical_time_constant_s"] = o.vertical_time_constant_s;
  in["duration_s"] = o.duration_s;
  in["output_interval_s"] = o.output_interval_s;
  in["step_s"] = o.step_s;
  in["trajectory"] = o.trajectory ? nlohmann::json{{"source", o.trajectory->source}, {"recorded", o.trajectory->recorded},
                                                   {"samples", o.trajectory->samples.size()}}
                                  : nlohmann::json(nullptr);
  j["inputs"] = in;

  nlohmann::json align;
  const BudgetResult& a = r.alignment;
  align["calibration_one_sigma_rad"] = {{"up", a.one_sigma.cone.up}, {"east", a.one_sigma.cone.east}, {"north", a.one_sigma.cone.north},
                                        {"total", a.one_sigma.total}};
  if (a.combined)
    align["combined_one_sigma_rad"] = {{"up", a.combined->cone.up}, {"east", a.combined->cone.east}, {"north", a.combined->cone.north},
                                       {"total", a.combined->total}};
  j["alignment"] = align;
  j["schuler_period_s"] = schuler_period_s(o.budget.earth);

  nlohmann::json t = nlohmann::json::array(), pn = t, pe = t, pd = t, ph = t, cep = t, vn = t, ve = t, vd = t, an = t, ae = t, ad = t,
                 roll = t, pitch = t, heading = t;
  const bool attitude = !r.points.empty() && r.points.front().attitude.has_value();
  for (const auto& p : r.points) {
    t.push_back(p.t_s);
    pn.push_back(p.position_m[0]);
    pe.push_back(p.position_m[1]);
    pd.push_back(p.position_m[2]);
    ph.push_back(p.horizontal_m);
    cep.push_back(p.cep50_m);
    vn.push_back(p.velocity_m_s[0]);
    ve.push_back(p.velocity_m_s[1]);
    vd.push_back(p.velocity_m_s[2]);
    an.push_back(p.attitude_ned_rad[0]);
    ae.push_back(p.attitude_ned_rad[1]);
    ad.push_back(p.attitude_ned_rad[2]);
    if (attitude) {
      roll.push_back(p.attitude->roll);
      pitch.push_back(p.attitude->pitch);
      heading.push_back(p.attitude->heading);
    }
  }
  j["times_s"] = t;
  j["position_one_sigma_m"] = {{"north", pn}, {"east", pe}, {"down", pd}, {"horizontal", ph}};
  j["cep50_m"] = cep;
  j["velocity_one_sigma_m_s"] = {{"north", vn}, {"east", ve}, {"down", vd}};
  j["attitude_error_ned_one_sigma_rad"] = {{"north", an}, {"east", ae}, {"down", ad}};
  j["attitude_one_sigma_rad"] = attitude ? nlohmann::json{{"roll", roll}, {"pitch", pitch}, {"heading", heading}} : nlohmann::json(nullptr);
  const NavigationPoint& end = r.points.back();
  j["final"] = {{"t_s", end.t_s},
                {"horizontal_m", end.horizontal_m},
                {"horizontal_nmi", end.horizontal_m / kNauticalMileM},
                {"cep50_m", end.cep50_m},
                {"cep50_nmi", end.cep50_m / kNauticalMileM}};
  j["drift_rate"] = {{"m_per_h", r.drift_rate_m_s * unit::kHour}, {"nmi_per_h", r.drift_rate_m_s * unit::kHour / kNauticalMileM},
                     {"definition", "horizontal one-sigma at the end over the duration"}};
  nlohmann::json c = nlohmann::json::array();
  for (const auto& k : r.contributors) c.push_back({{"name", k.name}, {"variance_m2", k.variance_m2}, {"share", k.share}});
  j["contributors"] = c;
  j["notes"] = r.notes;
  return j;
}

}  // namespace isu
