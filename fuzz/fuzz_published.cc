// libFuzzer target: the published reader (fuzz_readers.h).
#include "fuzz/fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, unsigned long size) {
  return isu::fuzz_reader("published", data, size);
}
