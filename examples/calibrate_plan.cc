// A laboratory calibration through isu's C++ API, as a consumer of the installed package runs it:
// the shipped 24-position plan (read from the package's own data, PREFIX/share/isu/cases/plans),
// readings simulated from the source's example instrument with its readout quantization, and the
// Ceres solve (the solver module PREFIX/lib/isu/isu_solver.so, found beside libisu.so). It prints
// the gyro-1 bias estimate against the truth and its one-sigma, and the chi-square against its
// degrees of freedom: both a property of the solve, not of where the package sits.
#include <cmath>
#include <cstdio>
#include <string>

#include <isu/calibration.h>

int main() {
  using namespace isu;
  const std::string plan_path = cases_dir("plans") + "/standard-24-with-rotations.json";
  const InstrumentSpec instrument = default_instrument_spec();  // the source's Chart 6-10 instrument
  SimulationOptions simulation;     // seed 1, quantization on, no further noise
  const Eigen::VectorXd truth = example_truth();
  const CalibrationReadings readings = simulate_readings(load_calibration_plan(plan_path), instrument, truth, simulation);
  SolveOptions solve;
  solve.quantization = readings.quantized;
  const CalibrationResult r = calibrate(readings, solve);
  // Flat index 0 is gyro 1's bias (deg/h), as isu calibrate's "parameters" list them.
  const double error_sigmas = (r.estimate[0] - truth[0]) / r.one_sigma[0];
  std::printf("plan %s: %d readings\n", "standard-24-with-rotations", r.residual_count);
  std::printf("gyro1 bias: estimate %.6f deg/h, truth %.6f deg/h, one-sigma %.2e deg/h (%+.2f sigma)\n", r.estimate[0], truth[0],
              r.one_sigma[0], error_sigmas);
  std::printf("chi2 %.1f on %d degrees of freedom\n", r.chi2, r.degrees_of_freedom);
  return std::abs(error_sigmas) < 5 ? 0 : 1;
}
