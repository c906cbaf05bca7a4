// isu caltime: calibration-coefficient errors against data time (Section 2.2, Appendix A).
#include <cmath>
#include <cstdio>
#include <optional>
#include <tuple>
#include <iostream>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "caltime/caltime.h"
#include "caltime/caltime_json.h"
#include "cli/args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/output_format.h"
#include "cli/text_table.h"
#include "models/data_time.h"
#include "models/enum_names.h"
#include "models/input_error.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {


template <typename E>
std::vector<E> choices(const Args& args, const std::string& name, const std::string& fallback, const std::vector<E>& all,
                       const char* (*label)(E)) {
  return parse_enum_list(split_commas(args.value_or(name, fallback)), "--" + name, all, label);
}

}  // namespace

int caltime_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("caltime"));
  check_command_outputs(args, command_spec("caltime"));
  const OutputFormat format = output_format(args);
  CaltimeConditions c;
  if (args.has("spec")) c.spec = load_instrument_spec(args.value("spec"), "--spec");
  apply_overrides(c.spec, args.values("set"), "--set");
  if (args.has("latitude")) c.earth.latitude_rad = parse_number_or_quantity(args.value("latitude"), dim::kAngle, unit::kDeg, "--latitude", "48.1, 48.1deg, 0.84rad");
  validate(c.earth, "--latitude", "--gravity", "--earth-rate");
  const CaltimeSpectra spectra = args.has("spectra") ? load_spectra(args.value("spectra"), "--spectra") : source_spectra();
  const auto sensors = choices(args, "sensor", "both", kAllSensors, sensor_name);
  const auto axes = choices(args, "axis", "both", kAllAxes, axis_name);
  const auto bubbles = choices(args, "bubble", "none", kAllBubbles, bubble_name);
  const auto kernels = choices(args, "kernel", "exact", kAllKernels, kernel_name);
  std::vector<double> dt_s;
  for (const auto& d : split_commas(args.value_or("dt", "2,5,10,15,20,30,40,50"))) {
    dt_s.push_back(data_time_s_from_minutes(parse_number_or_quantity(d, dim::kTime, unit::kMinute, "--dt", "10, 10min, 600s") / unit::kMinute,
                                            "--dt", d));
  }
  std::string target_term;
  double target_value = 0.0;
  if (args.has("target")) std::tie(target_term, target_value) = parse_target(args.value("target"), "--target");
  std::optional<CaltimePlan> plan;
  if (args.has("plan")) {
    plan = load_caltime_plan(args.value("plan"), "--plan");
    plan_time(c, spectra, kernels.front(), *plan);
  }

  // Every curve is computed before anything is printed: a spectrum that diverges for one sensor is
  // refused with one message, not after half a table.
  std::optional<std::pair<std::string, double>> target;
  if (!target_term.empty()) target = std::make_pair(target_term, target_value);
  const std::vector<CaltimeRow> rows = caltime_rows(c, spectra, sensors, axes, bubbles, kernels, dt_s, target);
  const std::string spectra_label = args.value_or("spectra", "the source's Tables A-1, A-2, A-3");
  const std::optional<nlohmann::json> plan_json =
      plan ? std::optional<nlohmann::json>(caltime_plan_to_json(*plan, kernels.front())) : std::nullopt;
  const nlohmann::json out = caltime_document(c, spectra, spectra_label, rows, plan_json);
  require_finite(out);  // checked before the table shows it
  const bool table = !args.flag("quiet") && !(args.has("out") && args.value("out") == "-");
  if (table) {
    std::printf("isu caltime: coefficient errors against data time (Charts 2-1..2-4); quantization worst case, noise one-sigma\n");
    // Each cell carries its unit: a gyro's bias-type error (beta1) in deg/h and an accelerometer's
    // (beta4) in ug; the relative errors (beta2, beta3) in ppm.
    std::vector<std::vector<std::string>> cells = {
        {"sensor", "axis", "bubble", "kernel", "data time", "quant. bias (beta1|4)", "quant. relative (beta2|3)", "noise bias (beta1|4)",
         "noise relative (beta2|3)"}};
    const auto bias = [](bool gyro, const CoefficientErrors& e) {
      return gyro ? format_cell("%.4g deg/h", e.beta1_deg_h) : format_cell("%.4g ug", e.beta4_g * 1e6);
    };
    const auto relative = [](bool gyro, const CoefficientErrors& e) { return format_cell("%.4g ppm", (gyro ? e.beta2 : e.beta3) * 1e6); };
    std::vector<std::string> target_lines;
    for (const CaltimeRow& row : rows) {
      const Sensor s = row.sensor;
      const SensorAxis a = row.axis;
      const bool g = s == Sensor::kGyro;
      if (row.target) {
        const TargetResult& t = *row.target;
        const std::string unit = t.term == "beta1" ? " deg/h" : t.term == "beta4" ? " g" : "";
        char line[512];
        if (t.dt_s)
          std::snprintf(line, sizeof line, "  target %s = %g%s: shortest data time %.2f min (quantization %.2f min, noise %.2f min) for %s %s",
                        t.term.c_str(), t.target, unit.c_str(), *t.dt_s / 60, *t.dt_quantization_s / 60, *t.dt_noise_s / 60,
                        sensor_name(s), axis_name(a));
        else if (t.dt_quantization_s)
          std::snprintf(line, sizeof line, "  target %s = %g%s: not reached by the noise within 1e7 s for %s %s", t.term.c_str(), t.target,
                        unit.c_str(), sensor_name(s), axis_name(a));
        else
          line[0] = '\0';
        if (line[0]) target_lines.push_back(line);
      }
      for (std::size_t i = 0; i < dt_s.size(); ++i) {
        const auto& q = row.curve.quantization[i];
        const auto& n = row.curve.noise[i];
        cells.push_back({sensor_name(s), axis_name(a), bubble_name(row.bubble), kernel_name(row.kernel), format_cell("%.4g min", dt_s[i] / 60),
                         bias(g, q), relative(g, q), bias(g, n), relative(g, n)});
      }
    }
    print_columns(std::cout, cells, 4);
    for (const auto& l : target_lines) std::cout << l << "\n";
  }
  if (plan && table) {
    std::printf("\nplan %s (%s kernel):\n", plan->name.c_str(), kernel_name(kernels.front()));
    for (const auto& p : plan->positions) {
      const auto& r = p.result;
      if (r.dt_s)
        std::printf("  %-40s %d x %8.2f min  (quantization %.2f min, noise %.2f min)\n", p.name.c_str(), p.count, *r.dt_s / 60,
                    *r.dt_quantization_s / 60, *r.dt_noise_s / 60);
      else
        std::printf("  %-40s %d x  not reachable: the noise stays above %g within 1e7 s\n", p.name.c_str(), p.count, p.target);
    }
    if (std::isfinite(plan->total_s)) std::printf("  total data time %.1f min (%.2f h)\n", plan->total_s / 60, plan->total_s / 3600);
    else std::printf("  total data time: not reachable (a target cannot be met)\n");
  }
  if (args.has("out")) {
    write_output(args.value("out"), output_text(out, format, 2), "--out");
    if (table) std::printf("\nwrote %s\n", args.value("out").c_str());
  }
  return 0;
}

}  // namespace isu
