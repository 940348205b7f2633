#pragma once
/// @file
/// The physics world's emergent errors pooled over evaluations (for `evaluate` and
/// `compare`): positional error at pickup and at arrival (exact pooled mean and sd
/// from each evaluation's mean, sd and count), detection, decoder and neighbour-count
/// miss rates, collisions, camera frames, failures; and the lab's terms (docs/iant-world.md):
/// the localisation and travel error profiles in 1 m bins of distance from the nest
/// (pooled exactly from each evaluation's per-bin counts, sums and sums of squares), the
/// tag detection probability and the neighbour detection probability.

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
/// results only the lab's terms: the localisation and travel profiles, the tag detection
/// probability (finds per look at a resource) and the neighbour detection probability.
nlohmann::json EmergentErrors(const std::vector<EvaluationResult>& results);

/// One error profile (`name` is "localisation_error" or "travel_error") pooled over the
/// successful `results`: a list of bins {from_m, to_m, n, mean_d_m, mean_x_m, mean_y_m,
/// sd_x_m, sd_y_m} (mean_d_m the events' mean distance from the nest), means null without
/// events and sds null below two (empty if the results carry no profile).
nlohmann::json PooledProfile(const std::vector<EvaluationResult>& results, const std::string& name);

}  // namespace formica::app
