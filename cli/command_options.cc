#include "cli/command_options.h"

#include <map>
#include <stdexcept>

namespace isu {
namespace {

// The options of `isu budget`, shared by `isu report` (the same spec and options).
std::vector<OptionSpec> budget_options() {
  return {
      {"spec", "FILE", "instrument spec (isu.instrument/1, docs/instrument-spec.md); default: the source's Chart 6-10 one-sigmas"},
      {"orientation", "NAME|FILE", "case1, case2, case3, case4, all, ypr=YAW,PITCH,ROLL (degrees), or an orientation file; comma-separated or repeated; default: all", true},
      {"latitude", "DEG", "geodetic latitude, -90 to 90 deg: a number of degrees, or with its unit (48.1deg, 0.84rad); default: 45"},
      {"method", "METHOD", "level, gyrocompass, mirror or all; comma-separated; default: level,gyrocompass"},
      {"dt", "MINUTES", "data time, 0.001 to 1e6 min: a number of minutes, or with its unit (10min, 600s, 0.5h): adds the readout "
                        "quantization and the noise parts and their combined one-sigma; default: none"},
      {"spectra", "FILE", "spectra file (isu.spectra/1) of the laboratory (and of the instruments' noise when the spec has none), "
                          "for the noise part; default: the source's Appendix A Tables A-1..A-3"},
      {"laboratory", "LAB", "the laboratory of the noise part: source (Appendix A's pier tilt and vibration), none (a still pier) or a "
                            "spectra file's tilt and vibration; the instruments' noise stays the spec's (or Table A-1); default: source"},
      {"bubble", "MODEL", "bubble-level compensation of the laboratory tilt in the noise part: none, model1 or model2; default: none"},
      {"set", "KEY=VALUE", "override a spec term with its unit, e.g. gyro.bias=0.01deg/h (repeatable)", true},
      {"earth-rate", "VALUE", "earth rate with its unit, 0.001 to 10000 deg/h; default: 15 deg/h (the source's)"},
      {"gravity", "VALUE", "gravity with its unit, 0.01 g to 10 g; default: 1 g = 9.80665 m/s^2"},
      {"aids", "LIST", "known quantities: latitude, g, omega, zenith (comma-separated) or none; default: none"},
  };
}

const OptionSpec kQuiet{"quiet", "", "print nothing but errors"};
const OptionSpec kFormat{"format", "json|csv", "the format of --out: JSON, or a CSV table (a header row, units in the column names, docs/csv.md); default: csv when --out ends in .csv, else json"};

// The budget's options for a command that takes the same spec and site but means some of them its own
// way: `help` replaces an option's text (and makes it single), an empty text leaves the option out.
std::vector<OptionSpec> budget_options_as(const std::map<std::string, std::string>& help) {
  std::vector<OptionSpec> out;
  for (OptionSpec o : budget_options()) {
    const auto it = help.find(o.name);
    if (it != help.end() && it->second.empty()) continue;
    if (it != help.end()) {
      o.help = it->second;
      o.repeatable = false;
    }
    out.push_back(o);
  }
  return out;
}

// The options that read a raw IMU log, shared by isu calibrate and isu allan (cli/log_options.h).
std::vector<OptionSpec> log_options() {
  return {{"log", "FILE", "a raw IMU log: time and six channels (gyro x y z, accelerometer x y z) a line"},
          {"log-gyro", "FILE", "the gyros' log (time and three channels), with --log-accel"},
          {"log-accel", "FILE", "the accelerometers' log (time and three channels), with --log-gyro"},
          {"log-format", "TEXT|FILE", "the log's columns and units, e.g. time=s,gyro=rate:counts,accelerometer=acceleration:counts, "
                                     "or an isu.log-format/1 file; default: time=s,gyro=rate:rad/s,accelerometer=acceleration:m/s^2"}};
}

// Options followed by more options.
std::vector<OptionSpec> join(std::vector<OptionSpec> a, const std::vector<OptionSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<CommandSpec> make_specs() {
  std::vector<CommandSpec> v;

  CommandSpec budget{"budget", "",
                     "Alignment error budget: exact sensitivities, one-sigma and worst case of level, gyrocompass and mirror "
                     "alignment for each orientation. With no options: the source's Chart 6-10 one-sigmas, all four "
                     "orientation cases, level and gyrocompass alignment at latitude 45 deg, as a table.",
                     budget_options()};
  budget.options.push_back({"target", "MEASURE=VALUE",
                            "the shortest data time at which the combined one-sigma meets a target, for each case and method: "
                            "azimuth, level, up, east, north or total, e.g. azimuth=1mrad (repeatable)",
                            true});
  budget.options.push_back({"units", "UNIT", "angles in the table: arcsec, mrad or deg (the JSON keeps rad and arcsec); default: arcsec"});
  budget.options.push_back({"out", "FILE|-", "write the JSON budget (isu.budget/1) to FILE, or - for standard output; default: none"});
  budget.options.push_back(kFormat);
  budget.options.push_back(kQuiet);
  v.push_back(budget);

  {
    // isu navigate: the budget's spec and site, one orientation and one method.
    std::vector<OptionSpec> nav = budget_options_as(
        {{"orientation", "the body's orientation at rest: case1, case2, case3, case4, ypr=YAW,PITCH,ROLL (degrees) or an orientation file; default: case1"},
         {"method", "the alignment: level, gyrocompass or mirror; default: gyrocompass"},
         {"dt", "the alignment's data time, 0.001 to 1e6 min (10min, 600s): adds its noise and quantization to the initial attitude; default: none"}});
    nav.push_back({"initial", "FROM", "the initial attitude error: aligned (the alignment's, correlated with the sensor errors), perfect (none) "
                                      "or independent (the alignment's one-sigmas, uncorrelated); default: aligned"});
    nav.push_back({"vertical", "CHANNEL", "the vertical channel: free (unstable), none (left out) or damped (barometric, --vertical-time-constant); default: none"});
    nav.push_back({"vertical-time-constant", "SECONDS", "the barometric loop's time constant, with or without its unit (100, 100s, 2min); default: 100 s"});
    nav.push_back({"trajectory", "FILE", "the trajectory to linearise about: legs (isu.trajectory/1: duration, speed, turn_rate or heading, "
                                         "climb_rate) or a recorded table (t_s lat_deg lon_deg alt_m roll_deg pitch_deg yaw_deg); default: at rest"});
    nav.push_back({"duration", "MINUTES", "the navigation time, a number of minutes or with its unit (60, 1h, 3600s), up to 30 days; default: 60 min"});
    nav.push_back({"output-interval", "SECONDS", "the time between output points (with or without its unit: 60, 1min); default: 60 s"});
    nav.push_back({"step", "SECONDS", "the longest discretisation step (exact at rest); default: 1 s"});
    nav.push_back({"times", "MINUTES,...", "the times of the terminal table, minutes or each with its unit; default: every tenth of the duration"});
    nav.push_back({"units", "UNIT", "lengths in the table: m or nmi (the JSON keeps metres and gives nmi beside); default: m"});
    nav.push_back({"out", "FILE|-", "write the result (isu.navigate/1) to FILE, or - for standard output; default: none"});
    nav.push_back(kFormat);
    nav.push_back(kQuiet);
    v.push_back({"navigate", "",
                 "What the calibration costs in navigation: the free-inertial position, velocity and attitude error of the aligned "
                 "system at rest by covariance propagation (phi-angle equations, Schuler loop, vertical channel), its initial "
                 "attitude the alignment budget's own function of the coefficient errors, and each source's share of the final "
                 "horizontal error. With no options: the source's Chart 6-10 instrument, case 1, gyrocompassing at 45 deg, 1 h.",
                 nav});
  }

  {
    // isu allocate: the budget's spec and site; the cases and methods come from the targets.
    std::vector<OptionSpec> al = budget_options_as(
        {{"orientation", ""},
         {"method", ""},
         {"spec", "the baseline spec: its mounting, pulse weights and noise shape, and with --at-most-baseline its one-sigmas as upper bounds; default: the source's Chart 6-10"},
         {"dt", "the alignment's data time, 0.001 to 1e6 min (10min, 600s): allocates each kind's quantization and noise too; default: none"}});
    al.insert(al.begin(), {"target", "CASE.METHOD.MEASURE=VALUE",
                           "a requirement on a one-sigma: CASE case1..case4 or all, METHOD level, gyrocompass, mirror or all, MEASURE azimuth, "
                           "level, up, east, north or total (MEASURE.worst: its worst case), e.g. all.gyrocompass.azimuth=1mrad; or "
                           "nav[.CASE.METHOD].AXIS@TIME=LENGTH, AXIS horizontal, north or east, e.g. nav.horizontal@1h=1nmi "
                           "(repeatable; at least one)",
                           true});
    al.push_back({"weight", "GROUP=W", "the cost of halving a one-sigma, by group (gyro.bias, accelerometer.misalignment, autocollimator, "
                                       "quantization, noise) or term (gyro2.bias); default: 1 each (repeatable)",
                  true});
    al.push_back({"at-most-baseline", "", "no one-sigma above the baseline spec's"});
    al.push_back({"weights", "FILE", "weights and least one-sigmas from a file (isu.weights/1: {\"weights\": {\"gyro.bias\": 3}, \"at_least\": "
                                     "{\"gyro.bias\": \"0.001 deg/h\"}}); --weight and --at-least add to it"});
    al.push_back({"at-least", "TERM=VALUE", "what technology can reach: no one-sigma of the group (gyro.bias) or term (gyro2.bias) or of the "
                                            "autocollimator below VALUE, with its unit, e.g. gyro.bias=0.001deg/h (repeatable)",
                  true});
    al.push_back({"catalogue", "FILE",
                  "the trade: candidate gyros, accelerometers and laboratories with their costs, and the costs per hour of calibration "
                  "and alignment (isu.catalogue/1, docs/allocation.md); finds the cheapest combination that meets every target, with "
                  "its calibration plan and alignment time, and the trade table of every combination"});
    al.push_back({"out", "FILE|-", "write the allocation (isu.allocation/1), or with --catalogue the trade (isu.trade/1), to FILE, or - for standard output"});
    al.push_back({"spec-out", "FILE|-", "write the allowable instrument spec (isu.instrument/1) for isu budget --spec; with --catalogue: the cheapest "
                                        "combination with its plan's one-sigmas"});
    al.push_back({"laboratory-out", "FILE|-", "with --dt: write the allowable laboratory (isu.spectra/1: the pier tilt and vibration scaled) "
                                              "for isu budget --spectra"});
    al.push_back({"plan-out", "FILE|-", "with --catalogue: write the cheapest combination's calibration plan (isu.plan/1)"});
    al.push_back({"plot", "FILE|-", "with --catalogue: write the chart of cost against the binding target's floor, with the front (SVG, by gnuplot)"});
    al.push_back(kQuiet);
    v.push_back({"allocate", "--target CASE.METHOD.MEASURE=VALUE [OPTIONS]",
                 "The source's own trade (Section 1), its allocation half: the largest allowable one-sigma of every coefficient, the "
                 "autocollimator and, with --dt, each kind's quantization and noise, that together meet every requirement "
                 "(maximising the weighted sum of their logarithms, NLopt), with the binding targets and the KKT residuals.",
                 al});
  }

  v.push_back({"caltime", "",
               "Calibration-coefficient errors beta1..beta4 against data time (Charts 2-1..2-4): readout quantization "
               "(worst case) and instrument and laboratory noise (one-sigma).",
               {{"spec", "FILE", "instrument spec; default: the source's Chart 6-10"},
                {"spectra", "FILE", "spectra file (isu.spectra/1); default: the source's Appendix A Tables A-1..A-3"},
                {"sensor", "KIND", "gyro, accelerometer or both; default: both"},
                {"axis", "AXIS", "vertical, horizontal or both; default: both"},
                {"bubble", "MODEL", "bubble-level compensation: none, model1, model2 or all; default: none"},
                {"kernel", "KERNEL", "exact, report or both; default: exact"},
                {"dt", "MINUTES,...", "data times, 0.001 to 1e6 min: numbers of minutes, or each with its unit (10min, 600s); default: 2,5,10,15,20,30,40,50"},
                {"target", "TERM=VALUE", "the shortest data time meeting a target, e.g. beta4=5e-6g or beta1=0.01deg/h"},
                {"plan", "FILE", "caltime plan (isu.caltime-plan/1): the total data time of its positions"},
                {"latitude", "DEG", "geodetic latitude in degrees; default: 45"},
                {"set", "KEY=VALUE", "override a spec term with its unit (repeatable)", true},
                {"out", "FILE|-", "write the curves (isu.caltime/1) to FILE, or - for standard output"},
                kFormat,
                kQuiet}});

  v.push_back({"import-noise", "FILE.yaml --out FILE|- [OPTIONS]",
               "An instrument spec (isu.instrument/1) from the imu.yaml of Kalibr or allan_variance_ros: gyroscope and "
               "accelerometer noise density and random walk become angle/velocity random walk and rate/acceleration random "
               "walk (docs/instrument-spec.md). isu budget --spec FILE.yaml reads the YAML directly.",
               {{"yaml", "FILE", "the imu.yaml (or give it as the first argument)"},
                {"base", "FILE", "the spec whose noise terms the YAML's replace; default: a spec with no calibration terms"},
                {"name", "TEXT", "the spec's name; default: the base's, or the YAML's path"},
                {"out", "FILE|-", "the spec to write, or - for standard output; required"},
                kQuiet}});

  v.push_back({"allan", "",
               "The overlapping Allan deviation of each channel of a static raw IMU log, with its confidence interval, and the "
               "fit of the IEEE Std 952 terms (quantization, random walk, bias instability, rate random walk, rate ramp), "
               "written as an instrument spec and a spectra file for isu budget and isu caltime (docs/lab-data.md).",
               join(log_options(), {
                {"channels", "LIST", "gx, gy, gz, ax, ay, az (comma-separated); default: all six"},
                {"calibration", "FILE", "an isu.calibration/1 with triads (isu calibrate --log --out): counts become units"},
                {"start", "SECONDS", "use the log from this time (it must be still from here); default: its first sample"},
                {"end", "SECONDS", "use the log up to this time; default: its last sample"},
                {"out", "FILE|-", "write the deviations and the fits (isu.allan/1)"},
                kFormat,
                {"spec-out", "FILE|-", "write the fitted noise as an instrument spec (isu.instrument/1)"},
                {"spectra-out", "FILE|-", "write the fitted noise as a spectra file (isu.spectra/1)"},
                {"deviation", "LIST", "the deviations: oadev (overlapping Allan), mdev (modified Allan), ohdev (overlapping Hadamard: blind "
                                      "to a rate ramp), totdev (total), comma-separated; default: oadev"},
                {"taus", "SET", "the tau set: octave, decade, all (every tau) or dense (20 per decade); default: octave"},
                {"confidence", "P", "the intervals' two-sided probability, 0.683 (one sigma) or 95%; default: 0.683"},
                {"allow-motion", "", "analyse a log that moves (refused otherwise, naming the moving spans)"},
                {"yaml-out", "FILE|-", "write the fitted noise as the imu.yaml of Kalibr and allan_variance_ros (isu import-noise reads it)"},
                {"plot", "FILE|-", "draw the deviations as an SVG (gnuplot): each channel's interval band, data and fit in one colour, the "
                                   "slope guides and the read-off N, B, K; gyros in deg/h, accelerometers in ug"},
                kQuiet})});

  v.push_back({"apply-calibration", "",
               "A raw IMU log in physical units through the triads of a table-less calibration (isu calibrate --log --out): "
               "physical = matrix (raw - bias), written as text (t gx gy gz ax ay az; s, rad/s, m/s^2).",
               join(log_options(), {
                {"calibration", "FILE", "the isu.calibration/1 with triads (isu calibrate --log --out); required"},
                {"out", "FILE|-", "the calibrated log to write, or - for standard output; required"},
                kQuiet})});

  v.push_back({"simulate-calibration", "",
               "Readings (isu.readings/1) of a multi-position calibration plan, from a truth instrument; or, with --log-out, "
               "a raw log of its samples as a rate table records them.",
               {{"plan", "FILE", "calibration plan (isu.plan/1); required"},
                {"truth", "FILE", "the truth coefficients; default: isu's example truth"},
                {"seed", "N", "random seed, a whole number from 0 to 2^53; default: 1"},
                {"noise", "MODEL", "the readings' noise: spec (the spec's own noise terms, in --laboratory), none (quantization only), source "
                                  "(Appendix A) or a spectra file; default: spec when the spec has noise terms, else none"},
                {"laboratory", "LAB", "with --noise spec: the laboratory's pier tilt and vibration: source (Appendix A), none, or a spectra "
                                       "file's; default: source"},
                {"quantization", "on|off", "readout quantization; default: on"},
                {"spec", "FILE", "instrument spec (pulse weights, mounting); default: the source's Chart 6-10"},
                {"out", "FILE|-", "the readings file to write, or - for standard output; required unless --log-out"},
                {"log-out", "FILE|-", "write a raw log of samples instead (t gx gy gz ax ay az, increments in pulses: "
                                      "--log-format time=s,gyro=increment:counts,accelerometer=increment:counts)"},
                {"log-rate", "HZ", "the log's sample rate, 1 to 10000 Hz; default: 100"},
                kQuiet}});

  v.push_back({"calibrate", "",
               "Calibration constants and their covariance from multi-position readings (Ceres), and the instrument spec "
               "for isu budget; or from a raw IMU log without a rate table (docs/lab-data.md).",
               join(join({{"readings", "FILE", "readings (isu.readings/1); or give a log"}}, log_options()), {
                {"plan", "FILE", "with a log: the rate table's plan (isu.plan/1) its positions follow, in order; without: no rate table"},
                {"spec", "FILE", "with a log and a plan: the instrument's pulse weights and mounting; with a log alone: the prior of the "
                                 "terms a table-less calibration cannot see (g-sensitivity, compliance, ...), its mounting and noise, "
                                 "for --spec-out (default: the source's Chart 6-10), and the prior a triad parameter the log cannot see, "
                                 "or sees worse than the spec, is held at (without --spec: refused, or reported weakly determined)"},
                {"gravity", "VALUE", "the local gravity magnitude with its unit, for a log; default: 9.80665 m/s^2"},
                {"initial-static", "SECONDS", "the log begins at rest this long (the detector's reference); default: without a plan, "
                                              "found from the data; with a plan, 30"},
                {"static-window", "SECONDS", "the moving-variance window of the static detector; default: without a plan, the best of "
                                             "0.5, 1 and 2; with a plan, 2"},
                {"static-threshold", "K", "still when the moving variance is below K times the initial rest's; default: the K, from 2 to 10, "
                                         "whose intervals fit gravity best"},
                {"min-interval", "SECONDS", "the shortest static interval kept; default: without a plan, one window; with a plan, 2"},
                {"sigma-from", "prior|fit|larger", "without a plan: the noise scale of the one-sigmas: each interval's own scatter "
                                                   "(prior), the fit's residuals (fit) or the larger; default: larger"},
                {"out", "FILE|-", "write the calibration (isu.calibration/1); default: none"},
                kFormat,
                {"spec-out", "FILE|-", "write the calibrated instrument spec (isu.instrument/1) for isu budget --spec"},
                {"hold-unobservable", "", "hold the coefficients the plan cannot observe at their nominal values"},
                {"noise", "MODEL", "with --readings: weigh the readings with this noise model instead of the one they carry: spec, none, "
                                  "source or a spectra file"},
                {"laboratory", "LAB", "with --noise spec: source (Appendix A), none or a spectra file; default: source"},
                {"prior", "FILE", "the spec whose one-sigmas a held coefficient keeps in --spec-out; default: the readings' spec"},
                {"robust", "", "Huber loss (scale 3) on the whitened residuals"},
                {"reduced", "", "add the source's reduced-equation estimates (Section 2.1.1) for comparison"},
                kQuiet})});

  v.push_back({"simulate", "[OPTIONS] | --merge FILE... --out FILE",
               "Monte Carlo alignment simulation and the estimators of Section 5 (default preset table5-1). "
               "--merge FILE... --out FILE merges the shards of one run into the single run.",
               {{"config", "FILE", "simulation config (isu.simulate-config/1)"},
                {"preset", "NAME", "a preset of cases/simulate (--list-presets); default: table5-1"},
                {"trials", "N", "trials, 1 to 100000000; default: the preset's"},
                {"threads", "N", "threads, 1 to 1024; default: all cores (results do not depend on it)"},
                {"seed", "N", "random seed, 0 to 9e15; default: the preset's"},
                {"shard", "i/n", "run the i-th of n blocks of trials (merge them with --merge)"},
                {"summary-only", "", "write the summaries without every trial's error (per_trial_arcsec): a tenth of the size; not with --shard"},
                {"quantization-mode", "MODE",
                 "counter (pulse counters with a random initial residual per trial and instrument) or per_interval "
                 "(each sample rounded alone); default: the config's"},
                {"out", "FILE|-", "write the results (isu.simulate/1) to FILE, or - for standard output"},
                {"merge", "", "merge shards: isu simulate --merge FILE... --out FILE"},
                kQuiet,
                {"list-presets", "", "list the presets and exit"}}});

  CommandSpec report{"report", "",
                     "Charts (gnuplot: SVG and PNG) and one HTML page: budgets, calibration time, alignment time, "
                     "contributors, the simulation and the verification table.",
                     budget_options()};
  report.options.push_back({"dir", "DIR", "the report's folder; default: report"});
  report.options.push_back({"target", "MEASURE=ANGLE", "a target of the answers' time-to-target table, as isu budget --target "
                                                       "(azimuth=1mrad, level=60arcsec, ...; repeatable)", true});
  report.options.push_back({"appendix", "verification|none", "after the answers: the source's verification (its Section 5 charts and every "
                                                             "published record) or nothing; default: verification for the source's own "
                                                             "inputs, none for a what-if"});
  report.options.push_back({"paper", "a4|letter", "the PDF's paper; default: a4"});
  report.options.push_back({"trials", "N", "the appendix's simulation trials per chart, 1 to 100000 (implies --appendix verification); default: 100"});
  report.options.push_back({"gnuplot", "PROGRAM|none", "the gnuplot program, or none to write data and scripts only; default: gnuplot"});
  report.options.push_back({"no-simulation", "", "leave out the appendix's simulation charts"});
  report.options.push_back({"pdf", "", "also print the page to report.pdf in the folder (headless Chromium), for archiving"});
  report.options.push_back({"chromium", "PROGRAM", "with --pdf: the Chromium program; default: chromium"});
  for (const auto& o : log_options()) report.options.push_back(o);  // a static log: its Allan deviation charts
  report.options.push_back({"calibration", "FILE", "with a log in counts: an isu.calibration/1 with triads (isu calibrate --log) for units"});
  report.options.push_back({"start", "SECONDS", "with a log: use it from this time (it must be still from here); default: its first sample"});
  report.options.push_back({"end", "SECONDS", "with a log: use it up to this time; default: its last sample"});
  report.options.push_back({"quiet", "", "print nothing but errors (no progress lines on standard error, no summary)"});
  v.push_back(report);

  CommandSpec design{"design-plan", "",
                     "The shortest calibration plan (isu.plan/1) whose readings meet target one-sigmas of the coefficients or of "
                     "the alignment budget, or the best one-sigmas for a fixed table time (docs/plan-design.md).",
                     {}};
  for (const auto& o : budget_options())
    if (o.name == "spec" || o.name == "latitude" || o.name == "set" || o.name == "earth-rate" || o.name == "gravity") design.options.push_back(o);
  design.options.push_back({"target", "COEF=VALUE", "a coefficient's target one-sigma with its unit: gyro.bias=0.01deg/h (each gyro), "
                                                    "gyro2.unbalance_I=0.02deg/h/g (one) (repeatable)", true});
  design.options.push_back({"budget-target", "CASE.METHOD.MEASURE=VALUE",
                            "a target one-sigma of the calibrated instrument's alignment budget (its calibration part), e.g. "
                            "case2.gyrocompass.azimuth=20arcsec; measures azimuth, level, up, east, north, total (repeatable)", true});
  design.options.push_back({"weak-from", "FILE", "targets from a table-less calibration (isu calibrate --log --out FILE): each weakly "
                                                 "determined or held parameter's coefficient, at the one-sigma the log gave the rest of "
                                                 "its group (its design_target) (repeatable)", true});
  design.options.push_back({"alignment-time", "DURATION", "the data time of the alignment a --budget-target is for, whose noise and "
                                                          "quantization are said beside the designed calibration part; default: 10 min"});
  design.options.push_back({"total-time", "DURATION", "instead of the shortest time: spend this table time best (A-optimal on the "
                                                      "targets, or on the spec's one-sigmas), e.g. 4h"});
  design.options.push_back({"prior-targets", "", "also hold every coefficient no target names to the spec's one-sigma (for the source's "
                                                 "spec: the Chart 6-10 calibration one-sigmas)"});
  design.options.push_back({"max-time", "DURATION", "the most table time a plan may take (moves and settling included); a target that needs "
                                                    "more is unreachable, with its floor; default: 8 h"});
  design.options.push_back({"max-total-time", "DURATION", "the same as --max-time (its earlier name)"});
  design.options.push_back({"max-positions", "N", "the most positions a plan may have (14 to 100000); default: 48"});
  design.options.push_back({"table", "FILE", "the table: {\"table\": {\"axes\": 1|2|4, \"max_rate\", \"move_time\", \"settle_time\", "
                                             "\"max_dwell\"}}; default: four-axis, 12 deg/s, 30 s move, 30 s settle, 20 min dwell"});
  design.options.push_back({"candidates", "LIST", "candidate positions: axes, diagonals, rotations (comma-separated) or none; default: all three"});
  design.options.push_back({"random", "N", "also N random directions up, at random headings; default: 0"});
  design.options.push_back({"seed", "N", "seed of the random directions; default: 1"});
  design.options.push_back({"candidate-plan", "FILE", "also the positions of this plan (isu.plan/1) as candidates"});
  design.options.push_back({"dwell-times", "LIST", "static data times to choose from, e.g. 60s,2min,5min; default: 60,90,120,180,300,600,1200 s"});
  design.options.push_back({"turns", "LIST", "whole turns to choose from for turning positions; default: 1,2,3,5,7,10,15,20"});
  design.options.push_back({"noise", "MODEL", "the readings' noise: spec (the spec's own noise terms, in --laboratory), none (quantization only), source "
                                  "(Appendix A) or a spectra file; default: spec when the spec has noise terms, else none"});
  design.options.push_back({"laboratory", "LAB", "with --noise spec: the laboratory's pier tilt and vibration: source (Appendix A), none, or a spectra "
                                       "file's; default: source"});
  design.options.push_back({"quantization", "on|off", "readout quantization; default: on"});
  design.options.push_back({"compare", "plans|none|FILES", "plans to compare with: the installed cases/plans, none, or files (comma-separated); default: plans"});
  design.options.push_back({"out", "FILE|-", "write the designed plan (isu.plan/1)"});
  design.options.push_back({"report", "FILE|-", "write the design report (isu.plan-design/1): targets, every coefficient's predicted "
                                                "one-sigma, times, the bound and the comparison"});
  design.options.push_back(kQuiet);
  v.push_back(design);

  v.push_back({"verify", "",
               "Recomputes every published number of the source and compares (exit 1 when one fails).",
               {{"published", "DIR", "the folder of published records; default: the installed cases/published"},
                {"summary", "", "print only the counts per chart as a Markdown table (docs/published-numbers.md is generated from it)"},
                {"json", "", "print every record's outcome as JSON, at full precision (ours, printed, difference, ok)"},
                kQuiet}});
  return v;
}

}  // namespace

const std::vector<CommandSpec>& command_specs() {
  static const std::vector<CommandSpec> specs = make_specs();
  return specs;
}

const CommandSpec& command_spec(const std::string& name) {
  for (const auto& s : command_specs())
    if (s.name == name) return s;
  throw std::out_of_range("no command " + name);
}

}  // namespace isu
