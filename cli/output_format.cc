#include "cli/output_format.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "models/document_csv.h"
#include "models/input_error.h"

namespace isu {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace

OutputFormat output_format(const Args& args) {
  const std::string out = args.has("out") ? args.value("out") : "";
  const std::string ext = out == "-" ? "" : lower_extension(out);
  if (!args.has("format")) return ext == ".csv" ? OutputFormat::kCsv : OutputFormat::kJson;
  const std::string f = args.value("format");
  if (f != "json" && f != "csv") throw InputError("--format", "\"" + excerpt(f) + "\" is not a format; allowed: json, csv");
  const OutputFormat format = f == "csv" ? OutputFormat::kCsv : OutputFormat::kJson;
  if ((format == OutputFormat::kCsv && ext == ".json") || (format == OutputFormat::kJson && ext == ".csv"))
    throw InputError("--out", "\"" + excerpt(out) + "\" ends in " + ext + " but --format is " + f + "; allowed: a name ending in ." + f +
                                  " (or another extension), or --format " + (f == "csv" ? "json" : "csv"));
  return format;
}

std::string output_text(const nlohmann::json& document, OutputFormat format, int indent) {
  if (format == OutputFormat::kCsv) return csv_text(document_csv(document));
  return document.dump(indent) + "\n";
}

}  // namespace isu
