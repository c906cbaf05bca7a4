#pragma once
/// \file
/// The isu.navigate/1 document (docs/navigation.md): the inputs, the alignment it started from, the
/// one-sigmas over time as columns beside `times_s` (position north, east, down and horizontal, CEP50,
/// velocity, attitude), the final horizontal error and drift rate in metres and nautical miles, the
/// contributors to the final horizontal variance and the notes.
#include <nlohmann/json_fwd.hpp>

#include "navigate/navigation.h"

namespace isu {

/// One international nautical mile (m).
inline constexpr double kNauticalMileM = 1852.0;

/// The result as isu.navigate/1.
nlohmann::json navigation_to_json(const NavigationResult& result);

}  // namespace isu
