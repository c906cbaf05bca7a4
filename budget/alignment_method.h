#pragma once
/// \file
/// The three alignment methods of Chart 3-1 and their optional aiding inputs
/// (Charts 4-1, 4-2: known latitude, known |g|, known Omega, known mirror zenith angle).
#include <string>
#include <vector>

#include "models/earth.h"

namespace isu {

/// The alignment methods of Chart 3-1.
enum class Method { kLevel, kGyrocompass, kMirror };

const char* method_name(Method m);  ///< "level", "gyrocompass", "mirror"
/// The method a name gives; an InputError naming `field` otherwise.
Method parse_method(const std::string& name, const std::string& field);

/// The aiding inputs of Charts 4-1 and 4-2.
struct AlignmentAids {
  bool known_latitude = false;  ///< gyrocompass: W.U = sin(latitude) instead of the measured value
  bool known_gravity = false;   ///< level, gyrocompass: U = g_meas / |g|_survey (not normalised)
  bool known_earth_rate = false;  ///< gyrocompass: W = w_meas / Omega_survey (not normalised)
  bool known_zenith = false;    ///< level: M1.U = cos(zenith of mirror 1) from the autocollimator
};

/// "latitude,g,omega,zenith" (any subset; "none" for none).
/// The methods named by `words` ("level", "gyrocompass", "mirror", or "all" for the three), as every
/// front end takes them.
std::vector<Method> parse_methods(const std::vector<std::string>& words, const std::string& field);

/// The aids of "latitude,g,omega,zenith" (any subset; "none" for none); InputError naming `field`.
AlignmentAids parse_aids(const std::string& list, const std::string& field);
/// The aids as parse_aids reads them.
std::string aids_to_string(const AlignmentAids& aids);

}  // namespace isu
