// isu: error budgets for the laboratory calibration and alignment of strapdown
// inertial sensing units. `isu help` lists the commands.
#include <cstring>
#include <iostream>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "models/input_error.h"
#include "models/version.h"

namespace {

void print_help(std::ostream& os) {
  os << "isu: alignment error budgets for strapdown inertial sensing units\n\n"
        "usage:\n"
        "  isu budget [--spec FILE] [--orientation case1|case2|case3|case4|all|FILE[,...]] [--latitude DEG]\n"
        "             [--method level|gyrocompass|mirror|all[,...]] [--dt MINUTES] [--set KEY=VALUE]...\n"
        "             [--earth-rate VALUE] [--gravity VALUE] [--aids latitude,g,omega,zenith|none]\n"
        "             [--out FILE|-] [--quiet]\n"
        "      With no options: the source's Chart 6-10 one-sigmas, all four orientation cases, level and\n"
        "      gyrocompass alignment at latitude 45 deg; a table on the terminal. --out writes the JSON budget.\n"
        "  isu caltime [--spec FILE] [--spectra FILE] [--sensor gyro|accelerometer|both] [--axis vertical|horizontal|both]\n"
        "              [--bubble none|model1|model2|all] [--kernel exact|report|both] [--dt MINUTES,...]\n"
        "              [--target TERM=VALUE] [--plan FILE] [--latitude DEG] [--set KEY=VALUE]... [--out FILE|-] [--quiet]\n"
        "      Calibration-coefficient errors against data time (Charts 2-1..2-4): quantization and noise.\n"
        "  isu simulate-calibration --plan FILE [--truth FILE] [--seed N] [--noise none|source|FILE] [--quantization on|off]\n"
        "              [--spec FILE] --out FILE\n"
        "      Readings of a multi-position calibration plan from a truth instrument.\n"
        "  isu calibrate --readings FILE [--out FILE] [--spec-out FILE] [--hold-unobservable] [--robust] [--reduced] [--quiet]\n"
        "      Calibration constants and their covariance (Ceres), and the instrument spec for isu budget.\n"
        "  isu simulate [--config FILE | --preset NAME] [--trials N] [--threads N] [--seed N] [--shard i/n]\n"
        "               [--out FILE|-] [--quiet] [--list-presets]\n"
        "      Monte Carlo alignment simulation and the estimators of Section 5 (default preset table5-1).\n"
        "  isu simulate --merge FILE... --out FILE\n"
        "      Merges the shards of one run into the single run.\n"
        "  isu report [the options of isu budget] [--dir DIR] [--trials N] [--no-simulation] [--spectra FILE]\n"
        "             [--gnuplot PROGRAM|none] [--quiet]\n"
        "      Charts (gnuplot: SVG and PNG) and one HTML page in DIR (default report/): budgets, calibration time,\n"
        "      alignment time, contributors, the simulation and the verification table.\n"
        "  isu verify [--published DIR] [--quiet]\n"
        "      Recomputes every published number in DIR (default cases/published) and compares.\n"
        "  isu help | --help | --version\n\n"
        "exit status: 0 success, 1 verification failed, 2 bad input, 3 singular geometry, 4 internal error,\n"
        "             5 an output could not be written\n";
}

int run_command(const std::string& command, int argc, char** argv) {
  if (command == "budget") return isu::budget_command(argc, argv);
  if (command == "verify") return isu::verify_command(argc, argv);
  if (command == "caltime") return isu::caltime_command(argc, argv);
  if (command == "simulate-calibration") return isu::simulate_calibration_command(argc, argv);
  if (command == "calibrate") return isu::calibrate_command(argc, argv);
  if (command == "simulate") return isu::simulate_command(argc, argv);
  if (command == "report") return isu::report_command(argc, argv);
  std::cerr << "isu: unknown command \"" << command << "\"; allowed: budget, caltime, simulate-calibration, calibrate, simulate, report, verify, help\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  isu::install_output_signal_cleanup();
  const bool help = argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h");
  const std::string command = help ? "help" : argv[1];
  try {
    int status = 2;
    if (help) {
      print_help(std::cout);
      status = argc < 2 ? 2 : 0;
    } else if (command == "--version" || command == "version") {
      std::cout << "isu " << isu::isu_version() << "\n";
      status = 0;
    } else {
      status = run_command(command, argc, argv);
    }
    // Whatever the command printed must have reached standard output (not a full disk, not a closed pipe).
    isu::flush_standard_output();
    return status;
  } catch (const isu::OutputError& e) {
    std::cerr << "isu " << command << ": " << e.what() << "\n";
    return 5;
  } catch (const isu::InputError& e) {
    std::cerr << "isu " << command << ": " << e.what() << "\n";
    return 2;
  } catch (const isu::GeometryError& e) {
    std::cerr << "isu " << command << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "isu " << command << ": error: " << e.what() << "\n";
    return 4;
  }
}
