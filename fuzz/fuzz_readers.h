#pragma once
// The readers under fuzzing (docs/hardening.md), one entry point shared by the libFuzzer
// targets (fuzz_*.cc, built with clang) and by the regression test of the normal suite
// (tests/test_fuzz_regressions.cc), which replays every kept input through the same code.
//
// A reader may accept its input or reject it with InputError (exit 2) or GeometryError
// (exit 3). Anything else escaping (another exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isu {

// "spec", "orientation", "plan", "readings", "spectra", "caltime_plan", "sim_config",
// "published", "set", "merge", "noise_yaml", "imu_log", "catalogue", "weights".
const std::vector<std::string>& fuzz_reader_names();

// Feeds the bytes to the named reader. Returns 0; lets any unexpected exception escape.
int fuzz_reader(const std::string& reader, const std::uint8_t* data, std::size_t size);

}  // namespace isu
