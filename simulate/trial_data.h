#pragma once
// One Monte Carlo trial's sensor data (Section 5.1.1, Figure 5-1): the quantized interval
// integrals of g.B (accelerometers, m/s) and w_E.B (gyros, rad) over steps x K intervals,
// and the true alignment matrix at each window's prediction time (window end + delay).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "simulate/gauss_markov.h"
#include "simulate/lab_motion.h"
#include "models/random_stream.h"
#include "simulate/sim_config.h"

namespace isu {

// Everything about a scenario (orientation, window, quantization, noise kind) that does
// not change from trial to trial, computed once.
struct ScenarioSetup {
  const SimConfig* config = nullptr;
  Mat3 T0 = Mat3::Identity();
  Window window;
  int steps = 1;
  Quantization quantization;
  HfNoiseKind noise = HfNoiseKind::kGaussian;
  double t_first_s = 0.0;                          // start of the first interval
  std::vector<IntervalMotionIntegrals> motion;     // per interval
  std::vector<Mat3> RL_at_prediction;              // per window: R_L(window end + delay)
  std::optional<Eigen::Matrix<double, 6, 6>> calibration_sqrt;
  // The sensors' noise over one interval (its exact sampling constants), computed once.
  std::optional<GaussMarkovInterval> gyro_noise_interval, accel_noise_interval;

  int intervals() const { return steps * window.K; }
  double window_end_s(int step) const { return t_first_s + (step + 1) * window.K * window.dt_s; }
};

ScenarioSetup make_scenario(const SimConfig& config, const Mat3& T0, const Window& window, int steps,
                            const Quantization& q, HfNoiseKind noise);

struct TrialData {
  Eigen::VectorXd accel;  // 3 per interval, m/s, quantized
  Eigen::VectorXd gyro;   // 3 per interval, rad, quantized
  // Per window, the east gyro's count error over the window in quanta: the east component (T0^t E
  // in the body) of the summed gyro count errors (quantized - true), over the gyro quantum (0
  // without one). A whole quantum is the source's "one quantum error" event.
  std::vector<double> east_gyro_quanta;
  std::vector<Mat3> T_true_at_prediction;  // per window
  // The prior's centre for this trial minus the model's (T0's): its static g and w_E components
  // (estimation.prior_centre drawn; zero when nominal).
  Eigen::Matrix<double, 6, 1> prior_centre_offset = Eigen::Matrix<double, 6, 1>::Zero();
};

TrialData simulate_trial(const ScenarioSetup& setup, RandomStream& rng);
// The same into `out`, whose storage is reused (a thread's trials one after another allocate nothing).
void simulate_trial(const ScenarioSetup& setup, RandomStream& rng, TrialData& out);

}  // namespace isu
