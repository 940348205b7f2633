#pragma once
/// @file
/// The physics world's emergent errors pooled over evaluations (for `evaluate` and
/// `compare`): positional error at pickup and at arrival (exact pooled mean and sd
/// from each evaluation's mean, sd and count), detection, decoder and neighbour-count
/// miss rates, collisions, camera frames, failures; and the lab's terms (docs/iant-world.md):
/// the localisation and travel error profiles in 1 m bins of distance from the nest
/// (pooled exactly from each evaluation's per-bin counts, sums and sums of squares), the
/// tag detection probability and the neighbour detection probability; and, in the same
/// bins, the return and recruit errors (an informed trip's true end against the true place
/// of the find behind its target: the robot's own, another robot's).

#include <vector>

#include <nlohmann/json.hpp>

#include "core/engine.h"

namespace formica::app {

/// True if a result comes from the physics world (it carries the emergent metrics).
bool IsPhysicsResult(const EvaluationResult& r);
/// True if a result carries errors to pool: the physics world's, or a grid world's
/// error profiles (its injected errors in the lab's terms).
bool HasEmergent(const EvaluationResult& r);

/// The pooled emergent errors of `results` (successful ones; failures listed). For grid
/// results only the lab's terms: the localisation, travel, return and recruit profiles, the tag detection
/// probability (finds per look at a resource) and the neighbour detection probability.
nlohmann::json EmergentErrors(const std::vector<EvaluationResult>& results);

/// One error profile (`name`: "localisation_error", "travel_error", "return_error" or
/// "recruit_error") pooled over the successful `results`: a list of bins {from_m, to_m, n,
/// mean_d_m, mean_x_m, mean_y_m, sd_x_m, sd_y_m, rms_m} (mean_d_m the events' mean distance
/// from the nest, rms_m the root mean square of the error's length), means and rms null
/// without events and sds null below two (empty if the results carry no profile).
nlohmann::json PooledProfile(const std::vector<EvaluationResult>& results, const std::string& name);

}  // namespace formica::app
