// isu allocate: maps the options to AllocateOptions, runs the engine (allocate/allocation.h), prints
// the targets, the most constrained terms and the KKT residuals, writes isu.allocation/1 and the spec.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "cli/budget_request_args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/text_table.h"
#include "models/input_error.h"
#include "models/output_file.h"
#include "models/units.h"

namespace isu {
namespace {

AllocateOptions allocate_options_from_args(const Args& args) {
  AllocateOptions o;
  o.budget = budget_request_from_args(args);
  if (args.values("target").empty()) throw InputError("--target", "missing; allowed: one or more CASE.METHOD.MEASURE=VALUE, e.g. all.gyrocompass.azimuth=1mrad");
  for (const auto& t : args.values("target"))
    for (auto& x : parse_allocation_targets(t, o.budget.earth.latitude_rad, "--target")) o.targets.push_back(std::move(x));
  for (const auto& w : args.values("weight")) {
    const auto eq = w.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--weight", "\"" + excerpt(w) + "\"; allowed: GROUP=W, e.g. gyro.bias=2");
    const std::string key = w.substr(0, eq);
    if (o.weights.count(key)) throw InputError("--weight", "\"" + excerpt(key) + "\" given twice; allowed: each group once");
    o.weights[key] = parse_number(w.substr(eq + 1), "--weight");
  }
  o.at_most_baseline = args.flag("at-most-baseline");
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
    u.push_back({"  " + x.name + (x.at_bound ? " (at its bound)" : ""), format_cell("%.4g", x.allowed), format_cell("%.4g", x.baseline), x.unit,
                 x.baseline > 0.0 ? format_cell("%.3g", x.allowed / x.baseline) : "-"});
  }
  print_columns(os, u, 1);
  os << "\nKKT residuals: stationarity " << format_number(r.stationarity, 3) << ", feasibility " << format_number(r.feasibility, 3)
     << ", complementarity " << format_number(r.complementarity, 3) << " (" << r.iterations << " evaluations)\n";
}

}  // namespace

int allocate_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("allocate"));
  check_command_outputs(args, command_spec("allocate"));
  const AllocateOptions o = allocate_options_from_args(args);
  const AllocationResult r = allocate(o);
  const bool to_stdout = (args.has("out") && args.value("out") == "-") || (args.has("spec-out") && args.value("spec-out") == "-");
  if (!args.flag("quiet") && !to_stdout) print_allocation(std::cout, o, r);
  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), allocation_to_json(o, r).dump(1) + "\n", "--out"});
  if (args.has("spec-out")) outputs.push_back({args.value("spec-out"), spec_to_json(r.spec).dump(2) + "\n", "--spec-out"});
  write_outputs(outputs);
  if (!args.flag("quiet") && !to_stdout) {
    if (args.has("out")) std::cout << "\nwrote " << args.value("out") << "\n";
    if (args.has("spec-out")) std::cout << "wrote the allowable spec for isu budget: " << args.value("spec-out") << "\n";
  }
  return 0;
}

}  // namespace isu
