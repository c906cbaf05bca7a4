// isu allocate: maps the options to AllocateOptions, runs the engine (allocate/allocation.h), prints
// the targets, the most constrained terms and the KKT residuals, writes isu.allocation/1 and the spec.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "allocate/trade.h"
#include "cli/budget_request_args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/text_table.h"
#include "models/input_error.h"
#include "models/output_file.h"
#include "models/units.h"
#include "reports/chart.h"
#include "reports/external_programs.h"
#include "reports/report_charts.h"

namespace isu {
namespace {

AllocateOptions allocate_options_from_args(const Args& args) {
  AllocateOptions o;
  o.budget = budget_request_from_args(args);
  if (args.values("target").empty()) throw InputError("--target", "missing; allowed: one or more CASE.METHOD.MEASURE=VALUE, e.g. all.gyrocompass.azimuth=1mrad");
  for (const auto& t : args.values("target"))
    for (auto& x : parse_allocation_targets(t, o.budget.earth.latitude_rad, "--target")) o.targets.push_back(std::move(x));
  if (args.has("weights")) {
    const AllocationWeights file = load_allocation_weights(args.value("weights"), "--weights");
    o.weights = file.weights;
    o.at_least = file.at_least;
  }
  for (const auto& w : args.values("weight")) {
    const auto eq = w.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--weight", "\"" + excerpt(w) + "\"; allowed: GROUP=W, e.g. gyro.bias=2");
    const std::string key = w.substr(0, eq);
    if (o.weights.count(key)) throw InputError("--weight", "\"" + excerpt(key) + "\" given twice (or in --weights too); allowed: each group once");
    o.weights[key] = parse_number(w.substr(eq + 1), "--weight");
  }
  o.at_most_baseline = args.flag("at-most-baseline");
  for (const auto& text : args.values("at-least")) {
    const auto [key, value] = parse_at_least(text, "--at-least");
    if (o.at_least.count(key)) throw InputError("--at-least", "\"" + excerpt(key) + "\" given twice (or in --weights too); allowed: each group or term once");
    o.at_least[key] = value;
  }
  std::string why;
  if (!o.IsValid(&why)) {
    if (why.rfind("AllocateOptions.weights.", 0) == 0) throw InputError("--weight", why.substr(std::string("AllocateOptions.weights.").size()));
    throw InputError("", why);
  }
  return o;
}

void print_allocation(std::ostream& os, const AllocateOptions& o, const AllocationResult& r) {
  os << "isu allocate: " << o.budget.spec.name << ", latitude " << format_number(o.budget.earth.latitude_rad / unit::kDeg) << " deg";
  if (o.budget.dt_s) os << ", alignment over " << format_number(*o.budget.dt_s / unit::kMinute) << " min";
  os << "\n\n";
  std::vector<std::vector<std::string>> t{{"target", "case", "method", "value", "target", "binding", "multiplier"}};
  for (const auto& x : r.targets) {
    const double u = x.target.navigation ? 1.0 : unit::kArcsec;
    const std::string unit_text = x.target.navigation ? " m" : " arcsec";
    t.push_back({x.target.text, x.target.orientation.name, method_name(x.target.method), format_cell("%.6g", x.value_rad / u) + unit_text,
                 format_cell("%.6g", x.target.target_rad / u) + unit_text, x.binding ? "yes" : "no", format_cell("%.4g", x.multiplier)});
  }
  print_columns(os, t, 3);
  // The terms the requirements squeeze most (the smallest ratio of allowed to baseline), then the rest in count.
  std::vector<const AllocatedTerm*> moved;
  int free = 0;
  for (const auto& term : r.terms) {
    if (term.free) ++free;
    else moved.push_back(&term);
  }
  std::stable_sort(moved.begin(), moved.end(), [](const AllocatedTerm* a, const AllocatedTerm* b) {
    const double ra = a->baseline > 0.0 ? a->allowed / a->baseline : INFINITY, rb = b->baseline > 0.0 ? b->allowed / b->baseline : INFINITY;
    return ra < rb;
  });
  os << "\nallowable one-sigmas (the " << std::min<std::size_t>(12, moved.size()) << " most squeezed of " << moved.size() << "; " << free
     << " terms no target depends on keep the baseline):\n";
  std::vector<std::vector<std::string>> u{{"  term", "allowed", "baseline", "unit", "allowed/baseline"}};
  for (std::size_t i = 0; i < moved.size() && i < 12; ++i) {
    const AllocatedTerm& x = *moved[i];
    u.push_back({"  " + x.name + (x.at_bound ? " (at its bound)" : x.at_least ? " (at its least)" : ""), format_cell("%.4g", x.allowed), format_cell("%.4g", x.baseline), x.unit,
                 x.baseline > 0.0 ? format_cell("%.3g", x.allowed / x.baseline) : "-"});
  }
  print_columns(os, u, 1);
  os << "\nKKT residuals: stationarity " << format_number(r.stationarity, 3) << ", feasibility " << format_number(r.feasibility, 3)
     << ", complementarity " << format_number(r.complementarity, 3) << " (" << r.iterations << " evaluations)\n";
}

std::string money(double x, const std::string& currency) {
  return format_cell("%.0f", x) + (currency.empty() ? "" : " " + currency);
}

void print_trade(std::ostream& os, const TradeOptions& o, const TradeResult& r) {
  const Catalogue& c = o.catalogue;
  os << "isu allocate --catalogue: " << c.name << ": " << c.gyros.size() << " gyros x " << c.accelerometers.size() << " accelerometers x "
     << c.laboratories.size() << " laboratories";
  if (c.alignment_times_s.size() > 1) os << " x " << c.alignment_times_s.size() << " alignment data times";
  os << " at " << format_number(o.budget.earth.latitude_rad / unit::kDeg) << " deg; calibration " << money(c.calibration_cost_per_hour, c.currency)
     << "/h, alignment " << money(c.alignment_cost_per_hour, c.currency) << "/h\n\n";
  std::vector<std::vector<std::string>> t{
      {"gyros", "accelerometers", "laboratory", "data min", "meets", "calibration h", "alignment min", "hardware", "total", "binding floor", ""}};
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const TradeRow& x = r.rows[i];
    const bool front = std::find(r.pareto.begin(), r.pareto.end(), i) != r.pareto.end();
    t.push_back({c.gyros[x.gyro].name, c.accelerometers[x.accelerometer].name, c.laboratories[x.laboratory].name,
                 format_cell("%.4g", x.data_time_s / unit::kMinute), x.feasible ? "yes" : "no",
                 x.feasible ? format_cell("%.3g", x.calibration_time_s / 3600.0) : "-",
                 x.feasible ? format_cell("%.3g", x.alignment_time_s / unit::kMinute) : "-", money(x.hardware_cost, c.currency),
                 x.feasible ? money(x.total_cost, c.currency) : "-", x.feasible ? format_cell("%.2f", x.binding_floor_ratio) : "-",
                 r.best && *r.best == i ? "cheapest" : front ? "front" : ""});
  }
  print_columns(os, t, 5);
  if (r.best) {
    const TradeRow& b = r.rows[*r.best];
    os << "\ncheapest: " << c.gyros[b.gyro].name << " + " << c.accelerometers[b.accelerometer].name << " in " << c.laboratories[b.laboratory].name
       << ": " << money(b.total_cost, c.currency) << " (hardware " << money(b.hardware_cost, c.currency) << ", calibration "
       << format_number(b.calibration_time_s / 3600.0, 3) << " h on " << b.positions << " positions for " << b.calibrated_terms
       << " coefficients, " << money(b.calibration_cost, c.currency) << "; alignment " << format_number(b.alignment_time_s / unit::kMinute, 3)
       << " min, " << money(b.alignment_cost, c.currency) << "); binding: " << b.binding_target << "\n";
  } else {
    os << "\nno combination meets every target:\n";
  }
  for (const TradeRow& x : r.rows)
    if (!x.feasible && (!r.best || x.failed_target.empty()))
      os << "  " << c.gyros[x.gyro].name << " + " << c.accelerometers[x.accelerometer].name << ", " << c.laboratories[x.laboratory].name << ": "
         << (x.failed_target.empty() ? "" : x.failed_target + ": ") << x.reason << "\n";
  if (r.best) {
    std::size_t infeasible = 0;
    for (const TradeRow& x : r.rows) infeasible += (!x.feasible && !x.failed_target.empty()) ? 1 : 0;
    if (infeasible) os << infeasible << " rows miss a target on their hardware alone (their reasons: --out)\n";
  }
}

int trade_command(const Args& args) {
  if (args.flag("at-most-baseline"))
    throw InputError("--at-most-baseline", "given with --catalogue; allowed: without it (the trade holds every one-sigma at most the instrument's own)");
  if (args.has("laboratory-out"))
    throw InputError("--laboratory-out", "given with --catalogue; allowed: without it (the trade's laboratories are the catalogue's)");
  TradeOptions o;
  {
    const AllocateOptions a = allocate_options_from_args(args);
    o.budget = a.budget;
    o.targets = a.targets;
    o.weights = a.weights;
    o.at_least = a.at_least;
  }
  o.catalogue = load_catalogue(args.value("catalogue"), "--catalogue");
  if (o.budget.dt_s) o.catalogue.alignment_times_s = {*o.budget.dt_s};
  o.budget.dt_s.reset();
  const TradeResult r = run_trade(o);
  // What the trade gives is written whatever else is missing; a spec or plan the result does not
  // have is said afterwards (exit 2), the rest written.
  std::vector<OutputItem> outputs;
  std::optional<InputError> missing;
  if (args.has("out")) outputs.push_back({args.value("out"), trade_to_json(o, r).dump(1) + "\n", "--out"});
  for (const char* key : {"spec-out", "plan-out"}) {
    if (!args.has(key)) continue;
    const std::string option = std::string("--") + key;
    if (!r.best) {
      if (!missing) missing.emplace(option, "no combination meets every target, so there is no spec or plan to write (the other outputs were written); allowed: without it");
      continue;
    }
    const TradeRow& b = r.rows[*r.best];
    if (option == "--spec-out") outputs.push_back({args.value(key), spec_to_json(*b.spec).dump(2) + "\n", option});
    else if (b.plan) outputs.push_back({args.value(key), calibration_plan_to_json(*b.plan).dump(2) + "\n", option});
    else if (!missing)
      missing.emplace(option, "the cheapest combination needs no calibration (its instruments' own one-sigmas meet every target), so there is no plan "
                              "to write (the other outputs were written); allowed: without it");
  }
  if (args.has("plot")) outputs.push_back({args.value("plot"), render_gnuplot_svg(gnuplot_svg_script({trade_chart(o, r)}), "--plot"), "--plot"});
  bool to_stdout = false;
  for (const auto& item : outputs) to_stdout = to_stdout || item.path == "-";
  if (!args.flag("quiet") && !to_stdout) print_trade(std::cout, o, r);
  write_outputs(outputs);
  if (missing) throw *missing;
  return r.best ? 0 : 1;
}

}  // namespace

int allocate_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("allocate"));
  check_command_outputs(args, command_spec("allocate"));
  if (args.has("catalogue")) return trade_command(args);
  for (const char* key : {"plan-out", "plot"})
    if (args.has(key)) throw InputError(std::string("--") + key, "given without --catalogue; allowed: with --catalogue (the trade) only");
  const AllocateOptions o = allocate_options_from_args(args);
  if (args.has("laboratory-out") && !o.budget.dt_s)
    throw InputError("--laboratory-out", "given without --dt; allowed: with --dt (the laboratory's tilt and vibration enter through the alignment's data time)");
  const AllocationResult r = allocate(o);
  const bool to_stdout = (args.has("out") && args.value("out") == "-") || (args.has("spec-out") && args.value("spec-out") == "-") ||
                         (args.has("laboratory-out") && args.value("laboratory-out") == "-");
  if (!args.flag("quiet") && !to_stdout) print_allocation(std::cout, o, r);
  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), allocation_to_json(o, r).dump(1) + "\n", "--out"});
  if (args.has("spec-out")) outputs.push_back({args.value("spec-out"), spec_to_json(r.spec).dump(2) + "\n", "--spec-out"});
  if (args.has("laboratory-out"))
    outputs.push_back({args.value("laboratory-out"), spectra_to_json(r.laboratory).dump(2) + "\n", "--laboratory-out"});
  write_outputs(outputs);
  if (!args.flag("quiet") && !to_stdout) {
    if (args.has("out")) std::cout << "\nwrote " << args.value("out") << "\n";
    if (args.has("spec-out")) std::cout << "wrote the allowable spec for isu budget: " << args.value("spec-out") << "\n";
    if (args.has("laboratory-out")) std::cout << "wrote the allowable laboratory for isu budget --spectra: " << args.value("laboratory-out") << "\n";
  }
  return 0;
}

}  // namespace isu
