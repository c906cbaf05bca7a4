// The Section 5 records' verdicts (verify/published_simulation.h): the band of a 10-trial rms is the
// distribution's, not a seed's. Against the chi-square closed form for normal errors, and by judging
// every Table 5-1..5-4 record with other seeds: each verdict stays what it is with verify's seed.
#include <cmath>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include "models/random_stream.h"
#include "verify/published.h"
#include "verify/published_simulation.h"

namespace isu {
namespace {

TEST(TenTrialBand, TheResampledBandIsTheChiSquareOneForNormalErrors) {
  // |N(0, 1)| errors: a 10-trial rms is sqrt(chi2_10 / 10); its central 99 % is [0.464, 1.587].
  std::vector<double> e;
  RandomStream rng(5, 0);
  for (int i = 0; i < 20000; ++i) e.push_back(std::abs(rng.normal()));
  const boost::math::chi_squared chi2(10.0);
  const double lo = std::sqrt(boost::math::quantile(chi2, 0.005) / 10.0), hi = std::sqrt(boost::math::quantile(chi2, 0.995) / 10.0);
  const auto [rlo, rhi] = resampled_rms_range(e, 10, 0.99, kVerifyGroups);
  // Within 3.5 standard deviations of the bootstrap's own scatter at these sizes (1.2 % and 0.8 %).
  EXPECT_NEAR(rlo, lo, 0.04 * lo);
  EXPECT_NEAR(rhi, hi, 0.03 * hi);
  // The same errors give the same band; 200 consecutive groups put the 99.5 % quantile on one or two.
  EXPECT_EQ(resampled_rms_range(e, 10, 0.99, kVerifyGroups), std::make_pair(rlo, rhi));
}

TEST(TenTrialBand, NoSection5VerdictDependsOnTheSeed) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "statistics checked in the regular build";
#endif
  const std::string dir = std::string(ISU_SOURCE_DIR) + "/cases/published";
  std::vector<PublishedRecord> records;
  for (const auto& r : load_published(dir))
    if (r.tolerance_rule == "ten_trial_rms_99") records.push_back(r);
  ASSERT_EQ(records.size(), 77u);
  SimulationVerifier verify_seed(std::string(ISU_SOURCE_DIR) + "/cases/simulate");
  const std::vector<VerifyOutcome> base = verify_records(records, std::ref(verify_seed));
  for (std::uint64_t seed : {2, 3, 4}) {
    SimulationVerifier other(std::string(ISU_SOURCE_DIR) + "/cases/simulate", seed);
    const std::vector<VerifyOutcome> o = verify_records(records, std::ref(other));
    for (std::size_t i = 0; i < o.size(); ++i)
      EXPECT_EQ(o[i].within, base[i].within) << records[i].id << " with seed " << seed << ": printed " << records[i].printed << ", band ["
                                             << o[i].low << ", " << o[i].high << "] against [" << base[i].low << ", " << base[i].high << "]";
  }
}

}  // namespace
}  // namespace isu
