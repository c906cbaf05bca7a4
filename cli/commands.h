#pragma once
// The isu subcommands. Each returns the process exit status; bad input is thrown as
// InputError (status 2) and geometry trouble as GeometryError (status 3) to main.
namespace isu {

int budget_command(int argc, char** argv);
int navigate_command(int argc, char** argv);
int allocate_command(int argc, char** argv);
int verify_command(int argc, char** argv);
int caltime_command(int argc, char** argv);
int simulate_calibration_command(int argc, char** argv);
int calibrate_command(int argc, char** argv);
int simulate_command(int argc, char** argv);
int report_command(int argc, char** argv);
int import_noise_command(int argc, char** argv);
int allan_command(int argc, char** argv);
int design_plan_command(int argc, char** argv);
int apply_calibration_command(int argc, char** argv);

}  // namespace isu
