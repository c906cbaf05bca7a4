#pragma once
/// \file
/// isu's version (the CMake project version, semantic versioning). Every JSON output carries it
/// as "isu_version"; `isu --version` prints it.
namespace isu {

/// isu's version (the CMake project version): "MAJOR.MINOR.PATCH".
const char* isu_version();

}  // namespace isu
