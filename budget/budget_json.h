#pragma once
// The JSON budget, schema "isu.budget/1" (docs/budget-json.md):
//   {"schema", "inputs": {...}, "results": [ one per orientation and method ]}
#include <nlohmann/json.hpp>

#include "budget/budget.h"

namespace isu {

nlohmann::json budget_to_json(const BudgetRequest& request, const std::vector<BudgetResult>& results);
nlohmann::json error_block_to_json(const ErrorBlock& block, const ComponentErrors& components, Method method);
// A block without component errors (the noise, quantization one-sigma and combined parts).
nlohmann::json error_block_to_json(const ErrorBlock& block);
// One --target's answers, one per result: {"measure", "target_rad", "target_arcsec", "basis", "results": [...]}.
nlohmann::json target_answers_to_json(const BudgetTarget& target, const std::vector<BudgetResult>& results,
                                      const std::vector<TargetAnswer>& answers);

// Throws std::runtime_error naming the path of the first non-finite number: the
// writer refuses to print a NaN or an infinity as if it were a result.
void require_finite(const nlohmann::json& j, const std::string& path = "");

}  // namespace isu
