// isu apply-calibration --log RAW --calibration cal.json --out calibrated.txt: a raw log in physical
// units, through the triads of a table-less calibration (imu_log/calibrated_log.h).
#include <cstdio>

#include "cli/args.h"
#include "cli/command_options.h"
#include "cli/commands.h"
#include "cli/log_options.h"
#include "models/output_file.h"
#include "imu_log/calibrated_log.h"
#include "models/input_error.h"

namespace isu {

int apply_calibration_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("apply-calibration"));
  if (!has_log(args)) throw InputError("--log", "missing; allowed: --log FILE, or --log-gyro FILE with --log-accel FILE");
  if (!args.has("calibration")) throw InputError("--calibration", "missing; allowed: the isu.calibration/1 of isu calibrate --log --out");
  if (!args.has("out")) throw InputError("--out", "missing; allowed: the calibrated log to write, or - for standard output");
  const RawToPhysical cal = raw_to_physical_from_calibration(args.value("calibration"), "--calibration");
  const ImuLog raw = log_from_args(args);
  const ImuLog out = apply_calibration(raw, cal);
  std::vector<std::string> comments = {
      "isu apply-calibration: " + raw.source + " through the triads of " + cal.source,
      "physical = matrix (raw - bias); time in s, gyros in rad/s, accelerometers in m/s^2",
  };
  if (!cal.frame.empty()) comments.push_back("frame: " + cal.frame);
  write_output(args.value("out"), imu_log_text(out, comments), "--out");
  if (!args.flag("quiet") && args.value("out") != "-")
    std::printf("isu apply-calibration: %zu samples of %s in rad/s and m/s^2: wrote %s\n", out.size(), raw.source.c_str(), args.value("out").c_str());
  return 0;
}

}  // namespace isu
