#pragma once
/// \file
/// The estimators of Section 5, the one registry of them: A, B, C as the source names them for
/// level alignment; D, E for gyrocompass; the iterative forms of C, and the combination the
/// source suggests (instantaneous g from C, average earth rate from D). Each has its code (as
/// configs and outputs spell it), its long name and its alignment method.
#include <string>

#include "budget/alignment_method.h"

namespace isu {

/// The estimators of Section 5.2: A..E, C iterative and asymptotic, and C with D.
enum class Estimator { kA, kB, kC, kCIterative, kCAsymptotic, kD, kE, kCD };

std::string estimator_code(Estimator e);  ///< "A", ..., "C-iterative", "C-asymptotic", "C+D"
std::string estimator_name(Estimator e);  ///< the long name
/// The alignment method the estimator uses.
Method estimator_method(Estimator e);
/// Whether it carries its posterior from window to window.
bool estimator_is_iterative(Estimator e);
/// The code, strictly; an InputError naming `field`, listing the codes and suggesting the nearest.
Estimator parse_estimator(const std::string& code, const std::string& field);

}  // namespace isu
