// libFuzzer target: the sim_config reader (fuzz_readers.h).
#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, unsigned long size) {
  return isu::fuzz_reader("sim_config", data, size);
}
