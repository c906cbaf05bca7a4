#pragma once
/// \file
/// A time-to-target answer in words, as the budget's table and the report print it: "12.3 min
/// (738 s)", "given by the autocollimator (met: 4.1 arcsec)", "never: ...; calibration part ...".
#include <string>
#include <vector>

#include "budget/budget.h"

namespace isu {

/// One target with its answers, one per budget result (in the results' order).
struct BudgetTargetAnswers {
  BudgetTarget target;  ///< The target.
  std::vector<TargetAnswer> answers;  ///< One answer per result.
};

/// The answers of `targets` for `results` (time_to_target with one noise cache for all).
std::vector<BudgetTargetAnswers> answer_targets(const BudgetRequest& request, const std::vector<BudgetResult>& results,
                                                const std::vector<BudgetTarget>& targets);

/// A data time `s` (s) in minutes as the budget prints it: "0.5 min", "12.3 min" (3 or 4 digits).
std::string minutes_text(double s);

/// The target as the user gave it ("1deg" from "total=1deg").
std::string target_as_given(const BudgetTarget& target);

/// `answer` (for `result`) in words, its angles in `unit_name` (`unit_rad` rad each, printed with
/// `angle_format`, e.g. "%.2f").
std::string target_answer_text(const BudgetResult& result, const BudgetTarget& target, const TargetAnswer& answer, double unit_rad,
                               const std::string& unit_name, const char* angle_format);

}  // namespace isu
