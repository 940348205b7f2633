// The footprint detector (see footprint_detector.h).
#include "physics/sensors/footprint_detector.h"

#include <Eigen/Geometry>

#include "physics/physics_world.h"
#include "physics/physics_keys.h"

namespace formica::physics {

namespace {

class FootprintDetector final : public ResourceDetector {
 public:
  FootprintDetector(const PhysicsSpec& spec, const PhysicsWorld& world) : spec_(spec), world_(world) {}

  bool FrameDue(long period) const override {
    (void)period;
    return true;
  }

 private:
  void Take(int i, long period, const std::vector<int>& known) override {
    (void)period, (void)known;
    X_RW_ = world_.RootPose(i).inverse();
  }
  // Its own miss (part of the measured detection miss rate), once per pass.
  bool SeesPass(Rng& draws) override {
    return !(spec_.footprint_miss_rate > 0) || draws.Uniform() >= spec_.footprint_miss_rate;
  }
  bool Senses(int k, bool pass_sees) const override {
    (void)k;
    return pass_sees;
  }
  bool WholeInView(int i, int k) const override {
    (void)i, (void)k;
    return false;
  }
  void Measure(int i, int k, std::vector<Sighting>& seen) const override {
    (void)i;
    const Vec2& p = world_.tags()[static_cast<std::size_t>(k)].p_W;
    const Eigen::Vector3d p_R = X_RW_ * Eigen::Vector3d(p.x(), p.y(), 0);
    seen.push_back({k, Vec2(p_R.x(), p_R.y())});
  }

  const PhysicsSpec& spec_;
  const PhysicsWorld& world_;
  Eigen::Isometry3d X_RW_ = Eigen::Isometry3d::Identity();  // the robot's pose at this frame, inverted
};

}  // namespace

std::unique_ptr<ResourceDetector> MakeFootprintDetector(const PhysicsSpec& spec, const PhysicsWorld& world) {
  return std::make_unique<FootprintDetector>(spec, world);
}

void DeclareFootprintKeys(PhysicsSchema& s) {
  s.Number("sensing.footprint.miss_rate", &PhysicsSpec::footprint_miss_rate, "probability", Interval::ClosedOpen(0, 1),
           "chance to miss a tag each time it enters the footprint");
}

}  // namespace formica::physics
