// isu navigate: maps the options to NavigateOptions, runs the engine (navigate/navigation.h), prints a
// table at the chosen times and the largest contributors, writes isu.navigate/1.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/budget_request_args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/output_format.h"
#include "cli/text_table.h"
#include "models/input_error.h"
#include "models/units.h"
#include "navigate/navigation_json.h"
#include "navigate/rest_error_model.h"

namespace isu {
namespace {

double seconds_option(const Args& args, const char* name, double fallback_s, double bare_unit_s, const char* examples) {
  if (!args.has(name)) return fallback_s;
  return parse_number_or_quantity(args.value(name), dim::kTime, bare_unit_s, std::string("--") + name, examples);
}

NavigateOptions navigate_options_from_args(const Args& args) {
  NavigateOptions o;
  o.budget = budget_request_from_args(args);
  if (o.budget.orientations.size() != 1 && args.has("orientation"))
    throw InputError("--orientation", "\"" + args.value("orientation") + "\" names " + std::to_string(o.budget.orientations.size()) +
                                          " orientations; allowed: one (navigation is at rest in one orientation)");
  o.orientation = args.has("orientation") ? o.budget.orientations.front() : nominal_case(1, o.budget.earth.latitude_rad);
  const std::vector<Method> methods = parse_methods(split_commas(args.value_or("method", "gyrocompass")), "--method");
  if (methods.size() != 1)
    throw InputError("--method", "\"" + args.value("method") + "\" names " + std::to_string(methods.size()) +
                                     " methods; allowed: one of level, gyrocompass, mirror");
  o.method = methods.front();
  if (args.has("initial")) o.initial = parse_initial_attitude(args.value("initial"), "--initial");
  if (args.has("vertical")) o.vertical = parse_vertical_channel(args.value("vertical"), "--vertical");
  if (args.has("vertical-time-constant") && o.vertical != VerticalChannel::kDamped)
    throw InputError("--vertical-time-constant", "given without --vertical damped; allowed: only with the damped vertical channel");
  o.vertical_time_constant_s = seconds_option(args, "vertical-time-constant", o.vertical_time_constant_s, 1.0, "100, 100s, 2min");
  o.duration_s = seconds_option(args, "duration", o.duration_s, unit::kMinute, "60, 60min, 1h, 3600s");
  o.output_interval_s = seconds_option(args, "output-interval", std::min(o.output_interval_s, o.duration_s), 1.0, "60, 60s, 1min");
  o.step_s = seconds_option(args, "step", std::min(o.step_s, o.output_interval_s), 1.0, "1, 1s, 0.5s");
  if (args.has("trajectory")) {
    if (args.has("duration")) throw InputError("--duration", "given with --trajectory; allowed: one of them (the trajectory sets the duration)");
    o.trajectory = load_trajectory(args.value("trajectory"), "--trajectory", o.budget.earth.latitude_rad,
                                   ned_from_uen() * o.orientation.T_earth_from_body, o.step_s);
    if (o.trajectory->recorded && args.has("orientation"))
      throw InputError("--orientation", "given with a recorded --trajectory; allowed: one of them (its first attitude is the orientation)");
  }
  std::string why;
  if (!o.IsValid(&why)) {
    // The options' own names in the message, not the struct's.
    for (const auto& [field, option] : std::vector<std::pair<std::string, std::string>>{
             {"NavigateOptions.duration_s", "--duration"},
             {"NavigateOptions.output_interval_s", "--output-interval"},
             {"NavigateOptions.step_s", "--step"},
             {"NavigateOptions.vertical_time_constant_s", "--vertical-time-constant"}})
      if (why.rfind(field, 0) == 0) throw InputError(option, why.substr(field.size() + 2));
    throw InputError("", why);
  }
  return o;
}

// The output points nearest each asked time (minutes, or with a unit), or every tenth of the run.
std::vector<std::size_t> table_rows(const Args& args, const NavigationResult& r) {
  std::vector<double> times;
  const double T = r.options.duration_s;
  if (args.has("times")) {
    for (const auto& item : split_commas(args.value("times"))) {
      const double t = parse_number_or_quantity(item, dim::kTime, unit::kMinute, "--times", "10, 42.2min, 600s");
      if (!(t >= 0.0 && t <= T * (1.0 + 1e-12)))
        throw InputError("--times", "\"" + item + "\" is outside the navigation; allowed: 0 to the duration, " + format_number(T / unit::kMinute) + " min");
      times.push_back(t);
    }
  } else {
    for (int i = 0; i <= 10; ++i) times.push_back(T * i / 10.0);
  }
  std::vector<std::size_t> rows;
  for (double t : times) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < r.points.size(); ++i)
      if (std::abs(r.points[i].t_s - t) < std::abs(r.points[best].t_s - t)) best = i;
    if (rows.empty() || rows.back() != best) rows.push_back(best);
  }
  return rows;
}

void print_navigation(std::ostream& os, const NavigationResult& r, const std::vector<std::size_t>& rows, bool nmi) {
  const NavigateOptions& o = r.options;
  const double L = nmi ? kNauticalMileM : 1.0;
  const char* lu = nmi ? "nmi" : "m";
  os << "isu navigate: " << o.budget.spec.name << ", " << o.orientation.name << ", " << method_name(o.method) << " alignment at latitude "
     << format_number(o.budget.earth.latitude_rad / unit::kDeg) << " deg";
  if (o.budget.dt_s) os << " over " << format_number(*o.budget.dt_s / unit::kMinute) << " min";
  os << "\ninitial attitude " << initial_attitude_name(o.initial) << ", vertical channel " << vertical_channel_name(o.vertical)
     << (o.trajectory ? ", along " + o.trajectory->source + " for " : std::string(", at rest for ")) << format_number(o.duration_s / unit::kMinute)
     << " min (Schuler period "
     << format_number(schuler_period_s(o.budget.earth) / unit::kMinute, 4) << " min)\n\n";
  std::vector<std::vector<std::string>> t;
  t.push_back({"t min", std::string("north ") + lu, std::string("east ") + lu, std::string("down ") + lu, std::string("horizontal ") + lu,
               std::string("CEP50 ") + lu, "v north m/s", "v east m/s", "heading arcsec"});
  for (std::size_t i : rows) {
    const NavigationPoint& p = r.points[i];
    const double heading = p.attitude ? p.attitude->heading : p.attitude_ned_rad[2];
    const char* f = "%.4g";
    t.push_back({format_cell("%.4g", p.t_s / unit::kMinute), format_cell(f, p.position_m[0] / L), format_cell(f, p.position_m[1] / L),
                 format_cell(f, p.position_m[2] / L), format_cell(f, p.horizontal_m / L), format_cell(f, p.cep50_m / L),
                 format_cell("%.3g", p.velocity_m_s[0]), format_cell("%.3g", p.velocity_m_s[1]), format_cell("%.4g", heading / unit::kArcsec)});
  }
  print_columns(os, t, 0);
  os << "\nhorizontal drift rate (one-sigma at the end over the duration): " << format_number(r.drift_rate_m_s * unit::kHour, 4) << " m/h, "
     << format_number(r.drift_rate_m_s * unit::kHour / kNauticalMileM, 4) << " nmi/h\n";
  os << "largest contributors to the final horizontal variance:\n";
  std::vector<std::vector<std::string>> c;
  for (std::size_t i = 0; i < r.contributors.size() && i < 8; ++i) {
    const auto& k = r.contributors[i];
    c.push_back({"  " + k.name, format_cell("%.1f %%", 100.0 * k.share)});
  }
  print_columns(os, c, 1);
  for (const auto& n : r.notes) os << "note: " << n << "\n";
}

}  // namespace

int navigate_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("navigate"));
  check_command_outputs(args, command_spec("navigate"));
  const bool nmi = args.has("units") && args.value("units") == "nmi";
  if (args.has("units") && !nmi && args.value("units") != "m")
    throw InputError("--units", "\"" + args.value("units") + "\"; allowed: m, nmi");
  const OutputFormat format = output_format(args);
  const NavigateOptions options = navigate_options_from_args(args);
  const NavigationResult r = run_navigation(options);
  const std::vector<std::size_t> rows = table_rows(args, r);
  const bool to_stdout = args.has("out") && args.value("out") == "-";
  std::string text;
  if (args.has("out")) text = output_text(navigation_to_json(r), format, 1);
  if (!args.flag("quiet") && !to_stdout) print_navigation(std::cout, r, rows, nmi);
  if (args.has("out")) {
    write_output(args.value("out"), std::move(text), "--out");
    if (!to_stdout && !args.flag("quiet")) std::cout << "\nwrote " << args.value("out") << "\n";
  }
  return 0;
}

}  // namespace isu
