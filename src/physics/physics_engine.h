#pragma once
/// @file
/// The physics engine, id "physics" (docs/model.md §6): what it derives from a world once at load
/// (the configuration, the URDF model, its body plan and the render scene, with the
/// checks that need them) and its one evaluation (a PhysicsSim run to the end).

#include <memory>
#include <string>
#include <vector>

#include "core/engine.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"
#include "physics/robot_model.h"
#include "render/scene.h"

namespace formica::physics {

/// What the physics engine derives from a world once: the configuration, the
/// robot model and its body plan (immutable, shared by every evaluation).
struct PhysicsData final : EngineData {
  PhysicsSpec spec;
  RobotModel model;
  RobotPlan plan;
  std::shared_ptr<const render::SceneDesc> scene;  ///< what the renderer draws (meshes loaded at load time)
};

/// The physics world's data of a loaded world (throws if it is not a physics world).
const PhysicsData& PhysicsDataOf(const WorldSpec& world);

/// The physics engine, id "physics".
class PhysicsEngine final : public Engine {
 public:
  PhysicsEngine();
  std::string id() const override { return "physics"; }
  std::string description() const override;
  std::vector<std::string> WorldSections() const override { return {"physics", "robot", "sensing", "render"}; }
  std::vector<KeyDoc> keys() const override { return PhysicsKeys(); }
  std::vector<ConfigError> Validate(const WorldSpec& world) const override;
  std::shared_ptr<const EngineData> Prepare(const WorldSpec& world, const ConfigNode& root) const override;
  EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                            const EvaluationSeeds& seeds) const override;
  /// Tells `progress` every 10 simulated seconds.
  EvaluationResult EvaluateWithProgress(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                        const ProgressFn& progress) const override;
  bool Traces() const override { return true; }
  EvaluationResult EvaluateTraced(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                  TraceLog& trace) const override;
};

}  // namespace formica::physics
