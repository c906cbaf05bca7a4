// The inputs the fuzzers found (fuzz/regressions/READER/) and their seeds (fuzz/seeds/READER/
// and the cases/ files they start from), replayed through the same readers in the normal
// build: each must be accepted or rejected with InputError/GeometryError, never crash.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <gtest/gtest.h>

#include "fuzz/fuzz_readers.h"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_of(const std::string& reader) {
  static const std::map<std::string, std::string> cases = {
      {"spec", "instruments"}, {"orientation", "orientations"}, {"plan", "plans"}, {"spectra", "spectra"},
      {"caltime_plan", "caltime"}, {"sim_config", "simulate"}, {"published", "published"},
      {"noise_yaml", "noise"}};
  std::vector<fs::path> dirs = {fs::path(ISU_SOURCE_DIR) / "fuzz/regressions" / reader, fs::path(ISU_SOURCE_DIR) / "fuzz/seeds" / reader};
  if (cases.count(reader)) dirs.push_back(fs::path(ISU_SOURCE_DIR) / "cases" / cases.at(reader));
  std::vector<fs::path> files;
  for (const auto& d : dirs)
    if (fs::is_directory(d))
      for (const auto& e : fs::directory_iterator(d))
        if (e.is_regular_file()) files.push_back(e.path());
  return files;
}

TEST(FuzzRegressions, EveryKeptInputIsAcceptedOrRejectedCleanly) {
  int replayed = 0;
  for (const auto& reader : isu::fuzz_reader_names()) {
    for (const auto& f : inputs_of(reader)) {
      std::ifstream in(f, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_NO_THROW(isu::fuzz_reader(reader, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()))
          << reader << ": " << f;
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 30);
}

TEST(FuzzRegressions, EveryReaderHasSeeds) {
  for (const auto& reader : isu::fuzz_reader_names()) EXPECT_FALSE(inputs_of(reader).empty()) << reader;
}

}  // namespace
