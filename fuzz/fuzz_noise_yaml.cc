// libFuzzer target: the Kalibr / allan_variance_ros imu.yaml reader (fuzz_readers.h).
#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, unsigned long size) {
  return isu::fuzz_reader("noise_yaml", data, size);
}
