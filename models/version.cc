#include "models/version.h"

#ifndef ISU_VERSION
#error "ISU_VERSION is set by models/CMakeLists.txt from the project version"
#endif

namespace isu {

const char* isu_version() { return ISU_VERSION; }

}  // namespace isu
