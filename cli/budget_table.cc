#include "cli/budget_table.h"
#include "cli/text_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "models/input_error.h"
#include "models/orientation.h"
#include "models/units.h"
#include "budget/target_answer_text.h"

namespace isu {
namespace {

std::string fmt(const char* f, double v) { return format_cell(f, v); }

std::string angle(double rad, const AngleUnit& u) {
  const double v = rad / u.rad;
  return fmt(u.name == "deg" ? "%.5f" : (u.name == "mrad" ? "%.4f" : "%.2f"), v);
}

// The three largest shares of a block's total rotation (at least 0.5 % each); false when none is.
bool print_top_contributors(std::ostream& os, const ErrorBlock& b) {
  int shown = 0;
  for (const auto& c : b.contributors) {
    if (shown == 3 || c.total < 0.005) break;
    os << (shown ? "," : "") << " " << c.name << " " << fmt("%.0f%%", 100.0 * c.total);
    ++shown;
  }
  return shown > 0;
}

// Two significant digits in plain notation: 495524 -> "500000", 0.0123 -> "0.012".
std::string two_digits(double v) {
  if (v == 0.0 || !std::isfinite(v)) return fmt("%.2g", v);
  const double e = std::floor(std::log10(std::abs(v)));
  const double r = std::round(v / std::pow(10.0, e - 1)) * std::pow(10.0, e - 1);
  return e >= 1 ? fmt("%.0f", r) : fmt(("%." + std::to_string(int(1 - e)) + "f").c_str(), r);
}


}  // namespace

AngleUnit parse_angle_unit(const std::string& text, const std::string& field) {
  if (text == "arcsec") return {"arcsec", unit::kArcsec};
  if (text == "mrad") return {"mrad", 1e-3};
  if (text == "deg") return {"deg", unit::kDeg};
  throw InputError(field, "\"" + excerpt(text) + "\" is not an angle unit of the table; allowed: arcsec, mrad, deg");
}

void print_budget_table(std::ostream& os, const BudgetRequest& req, const std::vector<BudgetResult>& results, const AngleUnit& u,
                        const std::vector<BudgetTargetAnswers>& targets) {
  os << "isu budget: " << req.spec.name << "\n"
     << "latitude " << fmt("%.4g", req.earth.latitude_rad / unit::kDeg) << " deg, earth rate "
     << fmt("%.5g", req.earth.earth_rate_rad_s / unit::kDegPerHour) << " deg/h, g "
     << fmt("%.6g", req.earth.gravity_m_s2) << " m/s^2, aids " << aids_to_string(req.aids);
  if (req.dt_s) os << ", data time " << minutes_text(*req.dt_s);
  os << "\n";
  // What the budget assumes (issue 29): the laboratory of the noise part, what each case is, and
  // where level alignment's azimuth comes from.
  if (req.dt_s) os << "laboratory: " << req.laboratory << (req.bubble == BubbleModel::kNone ? "" : std::string(", bubble ") + bubble_name(req.bubble)) << "\n";
  for (const auto& o : req.orientations) os << o.name << ": " << orientation_description(o) << "\n";
  if (std::find(req.methods.begin(), req.methods.end(), Method::kLevel) != req.methods.end())
    os << "level alignment: its azimuth is the autocollimator's (one-sigma "
       << fmt("%.4g", req.spec.autocollimator_azimuth_sigma_rad / unit::kArcsec) << " arcsec, the spec's autocollimator.azimuth)\n";
  os << "angles in " << u.name << "\n\n";

  std::vector<std::vector<std::string>> rows = {
      {"", "", "one-sigma", "", "", "", "worst case", "", "", ""},
      {"orientation", "method", "up", "east", "north", "total", "up", "east", "north", "total"}};
  if (req.dt_s) {
    rows[0].insert(rows[0].end(), {"quant. total", ""});
    rows[1].insert(rows[1].end(), {"bound", "attainable"});
  }
  bool marked = false;
  std::vector<std::vector<std::string>> roll_pitch_heading;
  for (const auto& r : results) {
    // Where the first-order analysis breaks down at the worst-case inputs, its worst case is only
    // an order of magnitude: two significant digits, marked.
    const bool breaks = r.linearization_breaks_down();
    marked = marked || breaks;
    auto worst = [&](double rad) { return breaks ? two_digits(rad / u.rad) + "*" : angle(rad, u); };
    std::vector<std::string> row = {r.orientation.name, method_name(r.method),
                                    angle(r.one_sigma.cone.up, u), angle(r.one_sigma.cone.east, u),
                                    angle(r.one_sigma.cone.north, u), angle(r.one_sigma.total, u),
                                    worst(r.worst_case.cone.up), worst(r.worst_case.cone.east),
                                    worst(r.worst_case.cone.north), worst(r.worst_case.total)};
    // "none": the instruments have no pulse output, so there is no quantization to bound.
    if (req.dt_s) {
      const bool none = !req.spec.gyro_pulse_output && !req.spec.accel_pulse_output;
      row.push_back(!r.quantization ? "-" : none ? "none" : angle(r.quantization->total, u));
      row.push_back(!r.quantization_attainable ? "-" : none ? "none" : angle(r.quantization_attainable->total, u));
    }
    rows.push_back(row);
  }
  print_columns(os, rows, 2);
  {
    // The same calibration part as roll, pitch and heading errors (B1 forward, B3 down).
    std::vector<std::vector<std::string>> att = {{"", "", "one-sigma", "", "", "worst case", "", ""},
                                                 {"orientation", "method", "roll", "pitch", "heading", "roll", "pitch", "heading"}};
    for (const auto& r : results) {
      if (!r.attitude_one_sigma || !r.attitude_worst_case) {
        att.push_back({r.orientation.name, method_name(r.method), "(B1 vertical: pitch 90 deg, roll and heading not separate)"});
        continue;
      }
      const AttitudeAngles& s1 = *r.attitude_one_sigma;
      const AttitudeAngles& w1 = *r.attitude_worst_case;
      const bool breaks = r.linearization_breaks_down();
      auto worst = [&](double rad) { return breaks ? two_digits(rad / u.rad) + "*" : angle(rad, u); };
      att.push_back({r.orientation.name, method_name(r.method), angle(s1.roll, u), angle(s1.pitch, u), angle(s1.heading, u),
                     worst(w1.roll), worst(w1.pitch), worst(w1.heading)});
    }
    roll_pitch_heading = std::move(att);
  }
  if (marked) os << "(*: the first-order analysis breaks down at the worst-case inputs: two significant digits; see the warnings below)\n";
  const auto defaulted = req.spec.defaulted_bounds();
  if (!defaulted.empty())
    os << "(worst case: " << defaulted.size() << " coefficients have no bound in the spec and use 3 x their one-sigma)\n";

  os << "\nroll, pitch and heading errors of the calibration part (yaw-pitch-roll Z-Y-X of B1 forward, B3 down from "
        "north-east-down):\n";
  print_columns(os, roll_pitch_heading, 2);

  if (req.dt_s) {
    os << "\nparts over the data time of " << minutes_text(*req.dt_s) << " (one-sigma; quantization as a uniform error within its bound, "
       << "bound / sqrt(3); combined = root sum of squares of the three parts):\n";
    std::vector<std::vector<std::string>> parts = {{"orientation", "method", "part", "up", "east", "north", "azimuth", "total"}};
    auto part_row = [&](const BudgetResult& r, const char* name, const ErrorBlock& b, bool first) {
      parts.push_back({first ? r.orientation.name : "", first ? method_name(r.method) : "", name, angle(b.cone.up, u),
                       angle(b.cone.east, u), angle(b.cone.north, u), angle(measure_value(b, ErrorMeasure::kAzimuth), u),
                       angle(b.total, u)});
    };
    for (const auto& r : results) {
      part_row(r, "calibration", r.one_sigma, true);
      if (!r.combined) {
        parts.push_back({"", "", "(mirror alignment reads no inertial instrument: no quantization or noise part)"});
        continue;
      }
      part_row(r, "quantization", *r.quantization_one_sigma, false);
      part_row(r, "noise", *r.noise, false);
      part_row(r, "combined", *r.combined, false);
    }
    print_columns(os, parts, 3);
    os << "largest contributors to the noise part's total rotation:\n";
    for (const auto& r : results) {
      if (!r.noise) continue;
      os << "  " << r.orientation.name << " " << method_name(r.method) << ":";
      os << (print_top_contributors(os, *r.noise) ? "\n" : " none (no noise)\n");
    }
    if (!req.spec.gyro_pulse_output || !req.spec.accel_pulse_output)
      os << "(no quantization part for the " << (!req.spec.gyro_pulse_output && !req.spec.accel_pulse_output ? "gyros and accelerometers"
                                                 : !req.spec.gyro_pulse_output ? "gyros" : "accelerometers")
         << ": the spec gives no pulse weight or resolution)\n";
  }

  for (const auto& t : targets) {
    os << "\ntime to " << measure_name(t.target.measure) << " <= " << target_as_given(t.target) << " (" << angle(t.target.target_rad, u) << " "
       << u.name << "; combined one-sigma):\n";
    for (std::size_t i = 0; i < results.size() && i < t.answers.size(); ++i) {
      const auto& r = results[i];
      const auto& a = t.answers[i];
      os << "  " << r.orientation.name << " " << method_name(r.method) << ": "
         << target_answer_text(r, t.target, a, u.rad, u.name, u.name == "deg" ? "%.5f" : (u.name == "mrad" ? "%.4f" : "%.2f")) << "\n";
    }
  }

  os << "\nlargest contributors to the one-sigma total rotation (share of its variance; with correlated coefficients the "
        "correlation terms' share, which may be negative, makes the shares add up to 100%):\n";
  for (const auto& r : results) {
    os << "  " << r.orientation.name << " " << method_name(r.method) << ":";
    if (!print_top_contributors(os, r.one_sigma)) os << " none (all one-sigmas are zero)";
    if (!req.spec.correlations.empty() && std::abs(r.one_sigma.correlation_share_total) >= 0.005)
      os << "; correlation terms " << fmt("%+.0f%%", 100.0 * r.one_sigma.correlation_share_total);
    os << "\n";
  }

  if (const auto held = req.spec.held_names(); !held.empty()) {
    os << "\nheld: " << held.size() << " coefficients were held at their prior value by the calibration (not estimated); their "
       << "one-sigma is the prior's:";
    for (std::size_t i = 0; i < held.size() && i < 8; ++i) os << " " << held[i];
    if (held.size() > 8) os << " and " << held.size() - 8 << " more";
    os << "\n";
  }
  for (const auto& r : results)
    if (r.linearization_breaks_down())
      os << "\nwarning: " << r.orientation.name << " " << method_name(r.method)
         << ": the first-order analysis breaks down here: at the worst-case inputs the exact total rotation is "
         << fmt("%.3g rad", r.check.exact_total_rotation_rad) << " against the linear " << fmt("%.3g rad", r.check.linear_total_rotation_rad)
         << " (they differ by more than " << fmt("%.0f%%", 100.0 * kLinearizationTolerance)
         << "); the worst-case numbers are first-order only\n";
  for (const auto& r : results)
    if (r.beyond_first_order())
      os << "\nwarning: " << r.orientation.name << " " << method_name(r.method) << ": the " << (r.combined ? "combined" : "calibration")
         << " one-sigma total rotation, " << fmt("%.3g rad", r.combined ? r.combined->total : r.one_sigma.total) << ", is beyond "
         << fmt("%.2g rad", kFirstOrderLimitRad) << ", where a first-order budget holds: it says only that this method cannot align "
         << "with these instruments, not how large the error is\n";
}

}  // namespace isu
