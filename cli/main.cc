// isu: error budgets for the laboratory calibration and alignment of strapdown
// inertial sensing units. `isu help` lists the commands.
#include <cstring>
#include <iostream>


#include "cli/args.h"
#include "cli/command_options.h"
#include "cli/commands.h"
#include "models/output_file.h"
#include "calibration/solver_module.h"
#include "models/input_error.h"
#include "models/version.h"

namespace {

// `isu --help`: every command with its summary, from the one table of commands and options.
void print_help(std::ostream& os) {
  os << "isu " << isu::isu_version() << ": alignment error budgets for strapdown inertial sensing units\n\n"
        "usage: isu COMMAND [OPTIONS]     (isu COMMAND --help lists the command's options, units and defaults)\n\n"
        "commands:\n";
  for (const auto& c : isu::command_specs()) {
    const auto stop = c.summary.find(". ");
    const std::string first_sentence = stop == std::string::npos ? c.summary : c.summary.substr(0, stop + 1);
    os << "  " << c.name << std::string(c.name.size() < 22 ? 22 - c.name.size() : 1, ' ') << first_sentence << "\n";
  }
  os << "  help [COMMAND]        this help, or a command's\n"
        "  --version             isu's version\n\n"
        "exit status: 0 success, 1 verification failed, 2 bad input, 3 singular geometry, 4 internal error,\n"
        "             5 an output could not be written\n";
}

// The engine names its own fields (SolveOptions.hold_unobservable); the command line says which
// of its options sets them.
std::string cli_wording(std::string message) {
  static const std::pair<const char*, const char*> kOptionOf[] = {
      {"SolveOptions.hold_unobservable", "--hold-unobservable"},
      {"SolveOptions.robust", "--robust"},
      {"StaticOptions.window_s", "--static-window"},
      {"StaticOptions.initial_static_s", "--initial-static"},
      {"StaticOptions.min_interval_s", "--min-interval"},
      {"StaticOptions.threshold_multiple", "--static-threshold"},
      {"TablelessOptions.gravity_m_s2", "--gravity"},
      {"DesignOptions.noise", "--noise"},
      {"DesignOptions.targets", "--target"},
      {"DesignOptions.total_time_s", "--total-time"},
      {"DesignOptions.candidates.dwell_s", "--dwell-times"},
      {"DesignOptions.candidates.turns", "--turns"},
      {"DesignOptions.candidates.random", "--random"},
      {"DesignOptions.max_positions", "--max-positions"},
      {"DesignOptions.max_total_time_s", "--max-time"},
      {"TablelessOptions.max_iterations", "the iteration limit"},
      {"BudgetRequest.spec.", "the spec (with --set): "},
      {"BudgetRequest.spectra: ", "--spec and --spectra: "},
      {"CaltimeConditions.spec.", "the spec (with --set): "},
      {"the trials in blocks (shards)", "the trials in shards (--shard i/n, merged with --merge)"},
  };
  for (const auto& [field, option] : kOptionOf)
    for (std::size_t at; (at = message.find(field)) != std::string::npos;) message.replace(at, std::strlen(field), option);
  return message;
}

// Every command's name, in the order of the help, for the messages that list them.
std::string command_names() {
  std::string names;
  for (const auto& c : isu::command_specs()) names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

int run_command(const std::string& command, int argc, char** argv) {
  if (command == "budget") return isu::budget_command(argc, argv);
  if (command == "navigate") return isu::navigate_command(argc, argv);
  if (command == "allocate") return isu::allocate_command(argc, argv);
  if (command == "verify") return isu::verify_command(argc, argv);
  if (command == "caltime") return isu::caltime_command(argc, argv);
  if (command == "simulate-calibration") return isu::simulate_calibration_command(argc, argv);
  if (command == "calibrate") return isu::calibrate_command(argc, argv);
  if (command == "simulate") return isu::simulate_command(argc, argv);
  if (command == "report") return isu::report_command(argc, argv);
  if (command == "import-noise") return isu::import_noise_command(argc, argv);
  if (command == "allan") return isu::allan_command(argc, argv);
  if (command == "design-plan") return isu::design_plan_command(argc, argv);
  if (command == "apply-calibration") return isu::apply_calibration_command(argc, argv);
  std::cerr << "isu: unknown command \"" << command << "\"; allowed: " << command_names() << ", help\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  isu::install_output_signal_cleanup();
  // The program's choice, not the library's: isu reports failures itself, in one message, so
  // Ceres' own log lines (glog) are not printed. The libraries leave glog's state alone. The
  // solver module applies it when (if) a command loads it.
  isu::set_solver_min_log_level(3);
  const bool help = argc < 2 || !std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h");
  const std::string command = help ? "help" : argv[1];
  try {
    int status = 2;
    if (help && argc > 2 && !std::strcmp(argv[1], "help")) {
      // isu help COMMAND
      try {
        std::cout << isu::command_help(isu::command_spec(argv[2]));
      } catch (const std::out_of_range&) {
        throw isu::InputError("help", "unknown command \"" + isu::excerpt(argv[2]) + "\"; allowed: " + command_names());
      }
      status = 0;
    } else if (help) {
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
  } catch (const isu::HelpShown&) {
    try {
      isu::flush_standard_output();
    } catch (const isu::OutputError& e) {
      std::cerr << "isu " << command << ": " << cli_wording(e.what()) << "\n";
      return 5;
    }
    return 0;
  } catch (const isu::OutputError& e) {
    std::cerr << "isu " << command << ": " << cli_wording(e.what()) << "\n";
    return 5;
  } catch (const isu::InputError& e) {
    std::cerr << "isu " << command << ": " << cli_wording(e.what()) << "\n";
    return 2;
  } catch (const isu::GeometryError& e) {
    std::cerr << "isu " << command << ": " << cli_wording(e.what()) << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "isu " << command << ": error: " << cli_wording(e.what()) << "\n";
    return 4;
  }
}
