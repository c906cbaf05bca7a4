#pragma once
// What a report was made from (issue 19): the spec and spectra files, every --set, the earth,
// the data times and isu's version. The page lists them, and the captions use them: a report
// made from other inputs never says "the source's Appendix A spectra" nor draws the source's
// printed points on another instrument's chart.
#include <string>
#include <vector>

#include "budget/budget.h"

namespace isu {

struct ReportInputs {
  std::string spec_file;     // empty: the built-in spec (the source's Chart 6-10 one-sigmas)
  std::string spectra_file;  // empty: the built-in Appendix A spectra
  std::vector<std::string> sets;  // each --set, as given
  std::string log_file, calibration_file;
  std::string laboratory;    // --laboratory as given; empty: the source's
  std::string command_line;  // the isu command as run

  // The source's own instrument, spectra and earth: its printed numbers (Section 3.3's
  // quantization formulas) belong on the charts.
  bool source_inputs(const BudgetRequest& request) const;
  // Where the instrument and laboratory noise come from, for captions ("the source's
  // Appendix A spectra", "the spectra of lab.json", "the spec's datasheet noise and ...").
  std::string noise_label(const BudgetRequest& request) const;
  // What differs from the source's inputs, "" when nothing does.
  std::string differences(const BudgetRequest& request) const;
};

}  // namespace isu
