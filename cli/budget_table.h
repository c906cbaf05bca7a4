#pragma once
#include <ostream>

#include "budget/budget.h"

namespace isu {

// The readable terminal table of a budget: per orientation and method, the one-sigma and
// worst-case cone angles and total rotation (arcsec), the quantization total (with --dt),
// and the largest contributors to the one-sigma total rotation.
void print_budget_table(std::ostream& os, const BudgetRequest& request, const std::vector<BudgetResult>& results);

}  // namespace isu
