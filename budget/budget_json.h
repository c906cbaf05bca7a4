#pragma once
/// \file
/// The JSON budget, schema "isu.budget/1" (docs/budget-json.md):
///   {"schema", "inputs": {...}, "results": [ one per orientation and method ]}
#include <nlohmann/json.hpp>

#include "budget/budget.h"

namespace isu {

/// The document as compact text, streamed without building the tree (most of a large budget's
/// cost was the tree): the same bytes as the tree's dump(). `targets`, when not null, is the
/// "targets" array (of target_answers_to_json). Throws std::runtime_error naming the first
/// non-finite number, as require_finite does.
std::string budget_json_text(const BudgetRequest& request, const std::vector<BudgetResult>& results,
                             const nlohmann::json& targets = nullptr);
/// The same document as a tree (parsed from the text, so the two cannot differ).
nlohmann::json budget_to_json(const BudgetRequest& request, const std::vector<BudgetResult>& results);
/// One --target's answers, one per result: {"measure", "target_rad", "target_arcsec", "basis", "results": [...]}.
nlohmann::json target_answers_to_json(const BudgetTarget& target, const std::vector<BudgetResult>& results,
                                      const std::vector<TargetAnswer>& answers);

/// Throws std::runtime_error naming the path of the first non-finite number: the
/// writer refuses to print a NaN or an infinity as if it were a result.
void require_finite(const nlohmann::json& j, const std::string& path = "");

}  // namespace isu
