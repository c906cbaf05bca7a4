#pragma once
// Turns the budget options (--spec, --orientation, --latitude, --method, --dt, --set,
// --earth-rate, --gravity, --aids) into a BudgetRequest. Shared by every command that
// takes "the same spec and options as isu budget".
#include <vector>

#include "budget/budget.h"
#include "cli/args.h"

namespace isu {

BudgetRequest budget_request_from_args(const Args& args);

}  // namespace isu
