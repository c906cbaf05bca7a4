#pragma once
/// \file
/// Where the shipped inputs (cases/: instrument specs, presets, published records) are found, in
/// this order:
///   1. $ISU_DATA_DIR/cases, when ISU_DATA_DIR is set (it must hold cases/);
///   2. ../share/isu/cases beside the program or library that holds this code: an installed isu
///      (PREFIX/bin/isu -> PREFIX/share/isu), a build tree (build/cli/isu -> build/share/isu, copied
///      there by every build), the Python module (up to four levels up: prefixes_beside_this_binary());
///   3. ./cases, when run from the top of a checkout.
/// Never a path compiled in: a build tree copied elsewhere, or an installed package moved to another
/// prefix (libisu.so finds PREFIX/share/isu beside itself), finds its own data, and with none of
/// these InputError names ISU_DATA_DIR.
#include <string>
#include <vector>

namespace isu {

/// The folder that holds cases/ (see above); throws InputError naming ISU_DATA_DIR when that is
/// set to a folder without cases/, or when no data is found.
std::string data_dir();

/// data_dir()/cases/SUB.
std::string cases_dir(const std::string& sub);

/// The folders the program or library that holds this code may have its data and solver module in
/// (as PREFIX/share/isu and PREFIX/lib/isu): its own folder and the four above it, nearest first
/// (PREFIX/bin/isu: PREFIX/bin, PREFIX, ...; a pip-installed module: site-packages/isu, ...; the
/// module of an installed prefix, PREFIX/lib/python3/dist-packages/isu/_isu.so: up to PREFIX).
/// Empty when the binary cannot be found.
std::vector<std::string> prefixes_beside_this_binary();

}  // namespace isu
