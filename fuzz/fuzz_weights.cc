// libFuzzer target: the weights reader (fuzz_readers.h).
#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, unsigned long size) {
  return isu::fuzz_reader("weights", data, size);
}
