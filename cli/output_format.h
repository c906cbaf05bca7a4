#pragma once
// --format json|csv of the commands that write a table (budget, caltime, allan, calibrate,
// navigate): the format of --out, from --format or else from --out's extension (.csv: CSV), and
// the document's text in it (models/document_csv.h).
#include <string>
#include <nlohmann/json.hpp>

#include "cli/args.h"

namespace isu {

enum class OutputFormat { kJson, kCsv };

// --format as given, or else --out's extension (".csv": CSV, else JSON). InputError naming both
// when --out's extension (.json or .csv) contradicts --format.
OutputFormat output_format(const Args& args);
// The document in `format`: JSON indented by `indent` (compact when negative), or its CSV table.
std::string output_text(const nlohmann::json& document, OutputFormat format, int indent);

}  // namespace isu
