#pragma once
/// \file
/// isu's documents as CSV tables (isu budget, caltime, allan, calibrate and navigate --format csv,
/// docs/csv.md): a header row, then one row per case, data time, tau, parameter or time step. Units
/// are in the column names (`total_arcsec`, `tau_s`, `north_m`), lower case, "/" as "_per_" and
/// "^2" as "2"; where rows have different units (a calibration's parameters) a `unit` column says
/// which. The numbers are the document's own, to the shortest text that reads back to the same double.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace isu {

/// A table: a header and rows of the same length.
struct CsvTable {
  std::vector<std::string> header;  ///< The column names.
  std::vector<std::vector<std::string>> rows;  ///< The rows, each as long as the header.
};

/// RFC 4180 text: fields with a comma, a quote or a line break quoted, quotes doubled; "\n" ends each row.
std::string csv_text(const CsvTable& table);
/// A unit as a column-name suffix: "deg/h" -> "deg_per_h", "m/s^2" -> "m_per_s2", "1" -> "".
std::string unit_suffix(const std::string& unit);

///@{
/// The table of one document kind.
CsvTable budget_csv(const nlohmann::json& budget);            ///< isu.budget/1: one row per orientation and method
CsvTable caltime_csv(const nlohmann::json& caltime);          ///< isu.caltime/1: one row per curve and data time
CsvTable allan_csv(const nlohmann::json& allan);              ///< isu.allan/1: one row per channel, deviation and tau
CsvTable calibration_csv(const nlohmann::json& calibration);  ///< isu.calibration/1: one row per parameter
CsvTable navigation_csv(const nlohmann::json& navigation);    ///< isu.navigate/1: one row per output time
///@}
/// The table of `document` by its schema; std::invalid_argument for another.
CsvTable document_csv(const nlohmann::json& document);

}  // namespace isu
