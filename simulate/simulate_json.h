#pragma once
/// \file
/// The simulation's JSON (isu.simulate/1, docs/simulation.md):
///   {"schema": "isu.simulate/1", "inputs": {...}, "results": [...]}
/// one result per configuration (estimator, orientation, window, quantization, word length,
/// noise, window step) with its rms, 95 % interval and (unless --summary-only) every trial's error in arcsec. The
/// summaries are computed from the per-trial values exactly as written, so a merge of
/// shards reproduces the single run bit for bit.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "simulate/simulation.h"

namespace isu {

/// `shard` is "i/n" or empty. Without `per_trial` the results carry their summaries only (no
/// per_trial_arcsec, per_trial_east_gyro_count_error_quanta): `isu simulate --summary-only`, since
/// 10^5 trials' errors are most of the output's size and time. A shard always carries them:
/// merging needs them. `config_as_read` is the configuration file's JSON as the front end read it
/// (none: null), echoed in the output's inputs.config so that shards of different files are not merged.
nlohmann::json simulation_to_json(const SimConfig& config, const std::string& preset, const SimOutput& output,
                                  const std::string& shard, bool per_trial = true, const nlohmann::json& config_as_read = nullptr);

/// The same document without the per-trial arrays (inputs.per_trial still says whether the
/// written document carries them): what the text table reads, and what the text is written from.
nlohmann::json simulation_summary_json(const SimConfig& config, const std::string& preset, const SimOutput& output,
                                       const std::string& shard, bool per_trial = true, const nlohmann::json& config_as_read = nullptr);

/// The document as compact text: the summary tree of `output` (simulation_summary_json) with every
/// trial's error streamed into it when its inputs.per_trial says so, rather than built as a tree
/// first (with 10^5 trials those arrays are most of the document and of its time): the bytes of
/// simulation_to_json(...).dump(). Throws std::runtime_error naming the first non-finite number,
/// as require_finite does.
std::string simulation_json_text(const nlohmann::json& summary, const SimOutput& output);

/// Merges shard outputs of one configuration (the same inputs, trial blocks that together
/// cover every trial once) into the whole run. Throws InputError naming the file otherwise.
nlohmann::json merge_simulations(const std::vector<nlohmann::json>& parts, const std::vector<std::string>& files);

/// The summary fields of a result from its per-trial errors (arcsec), and those errors unless
/// `per_trial` is false.
void set_summary(nlohmann::json& result, const std::vector<double>& per_trial_arcsec, bool per_trial = true);

}  // namespace isu
