#pragma once
// isu's version (the CMake project version, semantic versioning). Every JSON output carries it
// as "isu_version"; `isu --version` prints it.
namespace isu {

const char* isu_version();

}  // namespace isu
