#pragma once
// Terminal tables whose columns widen to their widest cell, so that no number pushes its
// neighbours out of line (a budget above 9,999 arcsec, a caltime error in ppm).
#include <ostream>
#include <string>
#include <vector>

namespace isu {

// The first `left` columns are left-aligned, the rest right-aligned; columns are two spaces apart.
void print_columns(std::ostream& os, const std::vector<std::vector<std::string>>& rows, int left);

// printf-style formatting of one number.
std::string format_cell(const char* format, double value);

}  // namespace isu
