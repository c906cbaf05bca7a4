#include "reports/report_inputs.h"

namespace isu {

bool ReportInputs::source_inputs(const BudgetRequest& request) const { return differences(request).empty(); }

std::string ReportInputs::differences(const BudgetRequest& r) const {
  std::vector<std::string> d;
  if (!spec_file.empty()) d.push_back("the spec " + spec_file);
  if (!sets.empty()) d.push_back(std::to_string(sets.size()) + (sets.size() == 1 ? " --set" : " --set options"));
  if (!spectra_file.empty()) d.push_back("the spectra " + spectra_file);
  if (!laboratory.empty() && laboratory != "source") d.push_back("the laboratory " + laboratory);
  const Earth e = Earth::source_default();
  if (r.earth.latitude_rad != e.latitude_rad) d.push_back("the latitude");
  if (r.earth.earth_rate_rad_s != e.earth_rate_rad_s) d.push_back("the earth rate");
  if (r.earth.gravity_m_s2 != e.gravity_m_s2) d.push_back("gravity");
  std::string out;
  for (std::size_t i = 0; i < d.size(); ++i) out += (i == 0 ? "" : i + 1 == d.size() ? " and " : ", ") + d[i];
  return out;
}

std::string ReportInputs::noise_label(const BudgetRequest& r) const {
  const std::string lab = spectra_file.empty() ? "the source's Appendix A spectra" : "the spectra of " + spectra_file;
  if (r.spec.has_instrument_noise()) return "the spec's datasheet noise with the laboratory terms of " + lab;
  return lab;
}

}  // namespace isu
