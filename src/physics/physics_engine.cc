// The physics engine: load-time preparation and checks, and one evaluation (see
// physics_engine.h).
#include "physics/physics_engine.h"

#include <algorithm>
#include <cmath>

#include <btBulletDynamicsCommon.h>

#include "physics/physics_sim.h"
#include "physics/render_scene.h"

namespace formica::physics {

namespace {

void NoProfileEnter(const char*) {}
void NoProfileLeave() {}

}  // namespace

const PhysicsData& PhysicsDataOf(const WorldSpec& world) {
  const auto* d = dynamic_cast<const PhysicsData*>(world.engine_data.get());
  FORMICA_THROW_UNLESS(d != nullptr, world.file, world.engine_id);
  return *d;
}

PhysicsEngine::PhysicsEngine() {
  // Bullet's built-in profiler keeps process-wide state on every step; formica
  // measures its own phases, so the profiler's zones are made no-ops.
  btSetCustomEnterProfileZoneFunc(&NoProfileEnter);
  btSetCustomLeaveProfileZoneFunc(&NoProfileLeave);
}

std::string PhysicsEngine::description() const {
  return "Bullet (double precision) world: iAnt robots from URDF with motor-driven wheels, rigid-body "
         "tags, odometry and compass localisation, footprint detector or rendered camera + AprilTag detector";
}

std::vector<ConfigError> PhysicsEngine::Validate(const WorldSpec& world) const {
  (void)world;
  return {};
}

std::shared_ptr<const EngineData> PhysicsEngine::Prepare(const WorldSpec& world, const ConfigNode& root) const {
  auto data = std::make_shared<PhysicsData>();
  data->spec = ReadPhysicsSpec(root);
  const PhysicsSpec& s = data->spec;
  CheckTimeBase(world, s);
  data->model = LoadRobotModel(s.model_file, DefaultUrdfOptions(s.model_file));
  data->plan = PlanRobot(data->model, s);
  CheckStart(world, root, s, data->plan);
  data->scene = MakeRenderScene(world, s, data->model, data->plan);
  const double need = std::max(s.travel_speed_m_s, s.search_speed_m_s) / data->plan.wheel_radius_m;
  if (need > std::min(data->plan.left_max_speed, data->plan.right_max_speed)) {
    // Blamed on the faster of the two speeds, where it was given (its line, or its --set).
    const char* key = s.search_speed_m_s > s.travel_speed_m_s ? "search_speed_m_s" : "travel_speed_m_s";
    const ConfigNode robot = root.Child("robot");
    const auto given = robot.Find(key);
    throw ConfigError(given ? given->Location() : robot.Location(), std::string("robot.") + key,
                      FormatDouble(std::max(s.travel_speed_m_s, s.search_speed_m_s)) + " m/s needs " + FormatDouble(need) +
                          " rad/s of the wheels, above the model's joint velocity limit");
  }
  return data;
}

EvaluationResult PhysicsEngine::Evaluate(const WorldSpec& world, const Genome& genome,
                                         const EvaluationSeeds& seeds) const {
  PhysicsSim sim(world, genome, seeds);
  sim.Run();
  return sim.Result();
}

EvaluationResult PhysicsEngine::EvaluateTraced(const WorldSpec& world, const Genome& genome,
                                               const EvaluationSeeds& seeds, TraceLog& trace) const {
  PhysicsSim sim(world, genome, seeds);
  sim.RunTraced(trace);
  return sim.Result();
}

EvaluationResult PhysicsEngine::EvaluateWithProgress(const WorldSpec& world, const Genome& genome,
                                                     const EvaluationSeeds& seeds, const ProgressFn& progress) const {
  constexpr double kEveryS = 10;  // simulated seconds between reports
  PhysicsSim sim(world, genome, seeds);
  double next_s = kEveryS;
  sim.set_step_observer([&](double time_s) {
    if (time_s < next_s) return;
    next_s = (std::floor(time_s / kEveryS) + 1) * kEveryS;
    progress(time_s);
  });
  sim.Run();
  return sim.Result();
}

}  // namespace formica::physics
