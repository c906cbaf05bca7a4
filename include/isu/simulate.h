#pragma once
/// \file
/// \brief The Monte Carlo alignment simulation of Section 5 (Tables 5-1 to 5-4).
///
/// isu::run_simulation runs a configuration (isu::load_sim_config, or a preset by
/// isu::preset_path) over a range of trials on worker threads, deterministic for any thread count:
/// the laboratory's motion, the instruments' readout, and the estimators A to E of the source, each
/// trial's azimuth error in arcsec. simulation_to_json gives the isu.simulate/1 document.
///
/// Errors: isu::InputError naming the field; a run that would exceed its memory or work limits is
/// refused before it starts (isu::simulation_over_limits).
#include "simulate/sim_config.h"
#include "simulate/simulate_json.h"
#include "simulate/simulation.h"
