#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "budget/budget.h"
#include "budget/target_answer_text.h"

namespace isu {

// The angle unit of the terminal table (--units): arcsec, mrad or deg.
struct AngleUnit {
  std::string name = "arcsec";
  double rad = 4.84813681109536e-06;
};
AngleUnit parse_angle_unit(const std::string& text, const std::string& field);


// The readable terminal table of a budget: per orientation and method, the one-sigma and
// worst-case cone angles and total rotation; with a data time, each case's parts (calibration,
// quantization, noise) and their combined one-sigma; the answers to the targets; the largest
// contributors (with the correlation terms' share); and the warnings (held coefficients, a
// first-order analysis that breaks down). Columns widen to their widest number.
void print_budget_table(std::ostream& os, const BudgetRequest& request, const std::vector<BudgetResult>& results,
                        const AngleUnit& unit = {}, const std::vector<BudgetTargetAnswers>& targets = {});

}  // namespace isu
