#include "models/cases_dir.h"

#include <filesystem>

#ifndef ISU_SOURCE_DIR
#define ISU_SOURCE_DIR "."
#endif

namespace isu {

std::string cases_dir(const std::string& sub) {
  const std::filesystem::path here = std::filesystem::path("cases") / sub;
  if (std::filesystem::is_directory(here)) return here.string();
  return (std::filesystem::path(ISU_SOURCE_DIR) / "cases" / sub).string();
}

}  // namespace isu
