#pragma once
/// \file
/// \brief The source's published numbers, recomputed (cases/published).
///
/// isu::verify_published recomputes every record of a folder (the package's own by default): the
/// budget's sensitivities and one-sigmas, the calibration times, the Monte Carlo tables; each
/// outcome says whether isu reproduces the printed number within its tolerance, or records a
/// known discrepancy with its reason and isu's own value (which must not move).
/// isu::verify_outcomes_to_json gives them as `isu verify --json` prints them.
///
/// Errors: isu::InputError naming the record's file and field.
#include "verify/published.h"
