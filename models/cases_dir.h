#pragma once
// Where the shipped inputs are: ./cases/SUB when run from a checkout's top, otherwise the
// source tree the program was built from (ISU_SOURCE_DIR).
#include <string>

namespace isu {

std::string cases_dir(const std::string& sub);

}  // namespace isu
