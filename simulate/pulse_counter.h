#pragma once
// A pulse counter on an incremental instrument output (Sections 2.1.2 and 5.3.2). A
// pulse-rebalanced gyro or a pulse-output accelerometer emits one pulse each time its
// accumulated input crosses a quantum; the counter's reading over a sample is the whole number
// of pulses emitted in it, and the fraction left over stays in the instrument and is carried
// into the next sample. At the start of the data that fraction is whatever the instrument had
// accumulated before: uniform over one quantum, drawn per trial and per instrument.
//
// So the count over any span is unbiased: its error is (residual at the start) - (residual at
// the end), within one quantum, and its long-run mean rate is the true rate. An input much
// smaller than a quantum over a window reads zero most of the time and one whole quantum with
// probability |input| / quantum: the source's "single trial in which there is one quantum
// error in the east-west gyro output". Rounding each sample alone (the other mode) never
// produces that event and is biased for such an input: it always reads zero.
#include <cmath>

namespace isu {

class PulseCounter {
 public:
  // initial_residual in [0, quantum); quantum 0: no quantization (the input passes through).
  PulseCounter(double quantum, double initial_residual) : quantum_(quantum), residual_(initial_residual) {}

  // The counted increment over one sample (a whole number of quanta, negative pulses for a
  // negative input) of the instrument's input increment over it.
  double count(double increment) {
    if (!(quantum_ > 0.0)) return increment;
    residual_ += increment;
    const double pulses = std::floor(residual_ / quantum_);
    residual_ -= pulses * quantum_;
    return pulses * quantum_;
  }

  double residual() const { return residual_; }  // in [0, quantum)

 private:
  double quantum_;
  double residual_;
};

}  // namespace isu
