#include "fuzz/fuzz_readers.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "allocate/trade.h"
#include "caltime/caltime.h"
#include "caltime/noise_integral.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"
#include "calibration/calibration_data.h"
#include "verify/published.h"
#include "calibration/calibration_plan.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/instrument_spec.h"
#include "models/noise_yaml.h"
#include "models/orientation.h"
#include "simulate/simulate_json.h"
#include "simulate/sim_config.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

// The readers that take a path get the bytes in a file of this process's own.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("isu-fuzz-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write_scratch(const std::string& name, const std::string& bytes) {
  const fs::path p = scratch(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

}  // namespace

const std::vector<std::string>& fuzz_reader_names() {
  static const std::vector<std::string> names = {"spec",         "orientation", "plan",      "readings", "spectra",
                                                 "caltime_plan", "sim_config",  "published", "set",      "merge",
                                                 "noise_yaml",   "imu_log",     "catalogue", "weights"};
  return names;
}

int fuzz_reader(const std::string& reader, const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    if (reader == "set") {
      InstrumentSpec spec = default_instrument_spec();
      std::istringstream lines(bytes);
      for (std::string line; std::getline(lines, line);) apply_override(spec, line);
      return 0;
    }
    if (reader == "orientation") {
      parse_orientation_argument(write_scratch("orientation.json", bytes).string(), 0.785);
      return 0;
    }
    if (reader == "readings") {
      load_readings(write_scratch("readings.json", bytes).string());
      return 0;
    }
    if (reader == "imu_log") {
      // The first line may be a --log-format; the rest a one-file log, read and searched for intervals.
      const auto nl = bytes.find('\n');
      LogFormat format;
      std::string body = bytes;
      if (nl != std::string::npos && bytes.rfind("format:", 0) == 0) {
        format = parse_log_format(bytes.substr(7, nl - 7), "fuzz");
        body = bytes.substr(nl + 1);
      }
      const ImuLog log = read_imu_log(write_scratch("log.txt", body).string(), format);
      StaticOptions o;
      o.initial_static_s = std::max(o.window_s, 0.5 * (log.t_s.back() - log.t_s.front()));
      if (o.IsValid(nullptr)) (void)detect_static_intervals(log, o, 4.0);
      return 0;
    }
    if (reader == "noise_yaml") {
      // The YAML reader, then the noise integrals its terms feed (what budget --dt does with them).
      const InstrumentSpec spec = noise_only_spec_from_yaml(write_scratch("imu.yaml", bytes).string(), "fuzz");
      for (int k = 0; k < 6; ++k) (void)average_variance(spec.instrument_noise(k), 600.0);
      return 0;
    }
    if (reader == "catalogue") {
      // A trade's catalogue beside a spec it may name ("spec.json"); the reader alone (a trade designs plans).
      write_scratch("spec.json", spec_to_json(default_instrument_spec()).dump());
      (void)load_catalogue(write_scratch("catalogue.json", bytes).string(), "fuzz");
      return 0;
    }
    if (reader == "weights") {
      const AllocationWeights w = load_allocation_weights(write_scratch("weights.json", bytes).string(), "fuzz");
      AllocateOptions o;
      o.weights = w.weights;
      o.at_least = w.at_least;
      (void)o.IsValid(nullptr);
      return 0;
    }
    if (reader == "caltime_plan") {
      load_caltime_plan(write_scratch("plan.json", bytes).string());
      return 0;
    }
    if (reader == "published") {
      const fs::path dir = scratch("published");
      fs::create_directories(dir);
      std::ofstream(dir / "records.json", std::ios::binary) << bytes;
      for (const auto& rec : load_published(dir.string())) {
        // Recompute the budget-engine records (the simulation ones need the presets).
        if (rec.quantity.evaluate) rec.quantity.evaluate();
      }
      return 0;
    }
    // The JSON readers proper, parsed as read_json_file parses every file.
    const nlohmann::json j = parse_json_text(bytes, "fuzz.json");
    if (reader == "spec") {
      // The spec, and the noise integrals of its datasheet terms.
      const InstrumentSpec spec = parse_instrument_spec(j, "fuzz.json");
      for (int k = 0; k < 6; ++k) (void)average_variance(spec.instrument_noise(k), 600.0);
    }
    else if (reader == "plan") parse_calibration_plan(j, "fuzz.json");
    else if (reader == "spectra") parse_spectra(j, "fuzz.json");
    else if (reader == "sim_config") {
      const SimConfig c = parse_sim_config(j, write_scratch("config.json", "").string());
      // What run_simulation checks before it starts: the config, then its estimate.
      if (std::string why; c.IsValid(&why)) (void)simulation_over_limits(c, c.trials);
    } else if (reader == "merge") {
      if (!j.is_array()) return 0;
      std::vector<nlohmann::json> parts(j.begin(), j.end());
      std::vector<std::string> names;
      for (std::size_t i = 0; i < parts.size(); ++i) names.push_back("part" + std::to_string(i));
      merge_simulations(parts, names);
    } else {
      throw std::logic_error("unknown fuzz reader " + reader);
    }
  } catch (const InputError&) {
  } catch (const GeometryError&) {
  }
  return 0;
}

}  // namespace isu
