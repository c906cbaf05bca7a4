// isu design-plan: the shortest calibration plan that meets target one-sigmas (docs/plan-design.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "budget/budget.h"
#include "budget/budget_json.h"
#include "calibration/plan_design.h"
#include "calibration/plan_design_report.h"
#include "calibration/plan_information.h"
#include "cli/args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/noise_option.h"
#include "models/output_file.h"
#include "cli/text_table.h"
#include "models/cases_dir.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

std::vector<double> parse_times(const std::string& text, const std::string& field) {
  std::vector<double> out;
  for (const auto& item : split_commas(text)) out.push_back(parse_quantity(item, dim::kTime, field, "60 s, 5 min"));
  return out;
}

std::vector<int> parse_turns(const std::string& text, const std::string& field) {
  std::vector<int> out;
  for (const auto& item : split_commas(text)) {
    const double n = parse_number(item, field);
    if (n != std::floor(n) || n < 1 || n > 1000)
      throw InputError(field, "\"" + excerpt(item) + "\" is not allowed; allowed: whole numbers of turns from 1 to 1000");
    out.push_back(int(n));
  }
  return out;
}

}  // namespace

int design_plan_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("design-plan"));
  check_command_outputs(args, command_spec("design-plan"));
  DesignOptions o;
  o.spec = args.has("spec") ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
  apply_overrides(o.spec, args.values("set"), "--set");
  auto given = [&](const char* name) { return args.has(name) ? std::optional<std::string>(args.value(name)) : std::nullopt; };
  o.earth = earth_from_text(args.has("latitude") ? parse_number_or_quantity(args.value("latitude"), dim::kAngle, unit::kDeg, "--latitude", "48.1, 48.1deg, 0.84rad") / unit::kDeg : Earth::source_default().latitude_rad / unit::kDeg,
                            given("earth-rate"), given("gravity"), {"--latitude", "--gravity", "--earth-rate"});
  if (args.has("table")) o.table = parse_table_limits(read_json_file(args.value("table"), "--table"), args.value("table"));
  if (args.has("candidates")) set_candidate_kinds(args.value("candidates"), "--candidates", o.candidates);
  if (args.has("random")) {
    const double n = parse_number(args.value("random"), "--random");
    if (n != std::floor(n) || n < 0 || n > 10000) throw InputError("--random", "\"" + excerpt(args.value("random")) + "\"; allowed: a whole number from 0 to 10000");
    o.candidates.random = int(n);
  }
  if (args.has("seed")) {
    const double s = parse_number(args.value("seed"), "--seed");
    if (s < 0 || s != std::floor(s) || s > 9007199254740992.0)
      throw InputError("--seed", "\"" + excerpt(args.value("seed")) + "\"; allowed: a whole number from 0 to 2^53");
    o.candidates.seed = std::uint64_t(s);
  }
  if (args.has("candidate-plan")) o.candidates.given = load_calibration_plan(args.value("candidate-plan"), "--candidate-plan").positions;
  if (args.has("dwell-times")) o.candidates.dwell_s = parse_times(args.value("dwell-times"), "--dwell-times");
  if (args.has("turns")) o.candidates.turns = parse_turns(args.value("turns"), "--turns");
  const NoiseOption noise = noise_option_from_args(args, o.spec);
  o.noise = noise_option_spectra(noise);
  const std::string q = args.value_or("quantization", "on");
  if (q != "on" && q != "off") throw InputError("--quantization", "\"" + excerpt(q) + "\"; allowed: on, off");
  o.quantization = q == "on";
  for (const auto& t : args.values("target"))
    for (auto& d : parse_coefficient_targets(t, "--target")) o.targets.push_back(d);
  for (const auto& t : args.values("budget-target")) o.targets.push_back(parse_budget_design_target(t, o.spec, o.earth, "--budget-target"));
  for (const auto& f : args.values("weak-from"))
    for (auto& d : weak_parameter_targets(f, "--weak-from")) o.targets.push_back(d);
  o.prior_targets = args.flag("prior-targets");
  // --max-time, and its earlier name --max-total-time (both kept: scripts use either).
  if (args.has("max-time") && args.has("max-total-time"))
    throw InputError("--max-total-time", "given with --max-time; allowed: one of them (the same limit)");
  for (const char* name : {"max-time", "max-total-time"})
    if (args.has(name)) o.max_total_time_s = parse_quantity(args.value(name), dim::kTime, std::string("--") + name, "8 h, 2 d");
  if (args.has("max-positions")) {
    const double n = parse_number(args.value("max-positions"), "--max-positions");
    if (n != std::floor(n) || n < kMinDesignPositions || n > 100000)
      throw InputError("--max-positions", "\"" + excerpt(args.value("max-positions")) + "\"; allowed: a whole number from " +
                                              std::to_string(kMinDesignPositions) + " (one reading of each gyro per position for its " +
                                              std::to_string(kGyroTermCount) + " terms) to 100000");
    o.max_positions = int(n);
  }
  if (args.has("total-time")) o.total_time_s = parse_quantity(args.value("total-time"), dim::kTime, "--total-time", "4 h, 90 min");
  if (o.targets.empty() && !o.total_time_s)
    throw InputError("--target", "missing; allowed: target one-sigmas (--target gyro.bias=0.01deg/h, --budget-target "
                                 "case2.gyrocompass.azimuth=20arcsec) or a total time to spend best (--total-time 4h)");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  // Everything the report needs is read before the design, which takes the time.
  const double alignment_s = args.has("alignment-time")
                                 ? parse_number_or_quantity(args.value("alignment-time"), dim::kTime, unit::kMinute, "--alignment-time", "10, 10min, 600s")
                                 : 10.0 * unit::kMinute;
  if (!(alignment_s > 0.0 && alignment_s <= 1e8))
    throw InputError("--alignment-time", "\"" + excerpt(args.value("alignment-time")) + "\" is " + format_number(alignment_s) +
                                             " s; allowed: above 0 s, up to 1e8 s");
  // The plans to compare with: the installed cases/plans, or the files given.
  std::vector<std::string> compare_files;
  const std::string compare = args.value_or("compare", "plans");
  if (compare == "plans") compare_files = plan_files(cases_dir("plans"));
  else if (compare != "none") compare_files = split_commas(compare);
  const std::vector<ComparedPlan> compared = load_compared_plans(compare_files, "--compare");

  const DesignResult r = design_plan(o);

  const PlanDesignReportInputs in = plan_design_report_inputs(o, r, noise, alignment_s, compared);
  const nlohmann::json report = plan_design_report_json(o, r, in);
  const std::vector<PlanComparison>& comparisons = in.comparisons;
  const std::vector<std::optional<AlignmentParts>>& alignment = in.alignment;
  require_finite(report);

  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), calibration_plan_to_json(r.plan).dump(1) + "\n", "--out"});
  if (args.has("report")) outputs.push_back({args.value("report"), report.dump(1) + "\n", "--report"});
  write_outputs(outputs);

  const bool to_stdout = (args.has("out") && args.value("out") == "-") || (args.has("report") && args.value("report") == "-");
  if (!args.flag("quiet") && !to_stdout) {
    if (o.total_time_s)
      std::printf("isu design-plan: %zu positions, %.4g h of table time of the %.4g h given (moves and settling included), from %d "
                  "candidates (%d design points)\n",
                  r.plan.positions.size(), r.total_time_s / 3600.0, *o.total_time_s / 3600.0, r.candidates, r.design_points);
    else std::printf("isu design-plan: %zu positions, %.4g h of table time (moves and settling included); no plan from these %d "
                     "candidates (%d design points) needs less than %.4g h (the relaxation's Lagrangian bound)\n",
                     r.plan.positions.size(), r.total_time_s / 3600.0, r.candidates, r.design_points, r.lower_bound_s / 3600.0);
    std::printf("noise: %s\n", noise_description(noise, o.spec).c_str());
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> head = {"target", "unit", "target 1-sigma", "designed"};
    for (const auto& c : comparisons) head.push_back(fs::path(c.file).stem().string());
    rows.push_back(head);
    for (std::size_t k = 0; k < r.targets.size(); ++k) {
      // The target as it was given ("0.3deg/h", "1.5e-6rad/s"), then its value in the unit column's.
      const std::string& text = o.targets[k].text;
      const auto eq = text.find('=');
      std::string target_text = format_number(r.targets[k].target, 4);
      if (eq != std::string::npos && text.substr(eq + 1) != target_text + r.targets[k].unit) target_text = text.substr(eq + 1) + " (" + target_text + ")";
      std::vector<std::string> row = {r.targets[k].name, r.targets[k].unit, target_text, format_number(r.targets[k].predicted, 4)};
      for (const auto& c : comparisons) row.push_back(c.predicted[k] ? format_number(*c.predicted[k], 4) : "held");
      rows.push_back(row);
    }
    std::vector<std::string> total = {"table time (h)", "", "", format_number(r.total_time_s / 3600.0, 4)};
    for (const auto& c : comparisons) total.push_back(format_number(c.total_time_s / 3600.0, 4));
    rows.push_back(total);
    std::ostringstream os;
    print_columns(os, rows, 2);
    std::fputs(os.str().c_str(), stdout);
    for (std::size_t k = 0; k < r.targets.size(); ++k) {
      if (!alignment[k]) continue;
      const auto& t = r.targets[k];
      const double u = o.targets[k].unit_si;
      std::printf("%s: the plan designs its calibration part (%s %s); over a %s min alignment its noise adds %s %s and its quantization "
                  "%s %s (isu budget --dt), %s %s in all%s\n",
                  t.name.c_str(), format_number(t.predicted, 4).c_str(), t.unit.c_str(), format_number(alignment_s / unit::kMinute, 4).c_str(),
                  format_number(alignment[k]->noise_rad / u, 4).c_str(), t.unit.c_str(), format_number(alignment[k]->quantization_rad / u, 4).c_str(),
                  t.unit.c_str(), format_number(alignment[k]->combined_rad / u, 4).c_str(), t.unit.c_str(),
                  alignment[k]->combined_rad > o.targets[k].sigma * (1 + 1e-9) ? ": above the target, which calibration alone cannot meet" : "");
    }
    if (args.has("out")) std::printf("the plan: %s\n", args.value("out").c_str());
  }
  return 0;
}

}  // namespace isu
