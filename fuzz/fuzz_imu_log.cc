// libFuzzer target: the raw IMU log reader and the static detector (fuzz_readers.h).
#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, unsigned long size) {
  return isu::fuzz_reader("imu_log", data, size);
}
