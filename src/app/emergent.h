#pragma once
/// @file
/// The physics world's emergent errors pooled over evaluations (for `evaluate` and
/// `compare`): positional error at pickup and at arrival (exact pooled mean and sd
/// from each evaluation's mean, sd and count), detection, decoder and neighbour-count
/// miss rates, collisions, camera frames, failures.

#include <vector>

#include <nlohmann/json.hpp>

#include "core/engine.h"

namespace formica::app {

/// True if a result comes from the physics world (it carries the emergent metrics).
bool IsPhysicsResult(const EvaluationResult& r);

/// The pooled emergent errors of `results` (successful ones; failures listed).
nlohmann::json EmergentErrors(const std::vector<EvaluationResult>& results);

}  // namespace formica::app
