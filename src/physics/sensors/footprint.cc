// The geometry of a robot's view: footprint, tags in it, gating (see footprint.h).
#include "physics/sensors/footprint.h"

#include <algorithm>
#include <cmath>

#include <btBulletDynamicsCommon.h>

#include "physics/physics_world.h"

namespace formica::physics {

FootprintGeometry::FootprintGeometry(const WorldSpec& world, const PhysicsSpec& spec, const PhysicsWorld& physics)
    : world_(world), spec_(spec), physics_(physics) {
  const double half = 0.5 * world_.arena.size_m;
  buckets_ = static_cast<int>(std::ceil(world_.arena.size_m / bucket_m_)) + 1;
  bucket_tags_.assign(static_cast<std::size_t>(buckets_) * static_cast<std::size_t>(buckets_), {});
  const std::vector<PhysicsTag>& tags = physics_.tags();
  for (std::size_t k = 0; k < tags.size(); ++k) {
    const Vec2& p = tags[k].p_W;
    const int bx = std::clamp(static_cast<int>((p.x() + half) / bucket_m_), 0, buckets_ - 1);
    const int by = std::clamp(static_cast<int>((p.y() + half) / bucket_m_), 0, buckets_ - 1);
    bucket_tags_[static_cast<std::size_t>(by * buckets_ + bx)].push_back(static_cast<int>(k));
  }
}

std::vector<Vec2> FootprintGeometry::Footprint(int i) const {
  const Eigen::Isometry3d X_WC = physics_.CameraPose(i);
  const double th = std::tan(0.5 * spec_.camera_hfov_rad), tv = std::tan(0.5 * spec_.camera_vfov_rad());
  // Corner rays in the camera link frame: +x optical axis, +y image left, +z image up.
  const double sy[4] = {1, -1, -1, 1}, sz[4] = {1, 1, -1, -1};
  std::vector<Vec2> quad;
  const Eigen::Vector3d o = X_WC.translation();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d d = X_WC.linear() * Eigen::Vector3d(1, sy[k] * th, sz[k] * tv);
    if (!(d.z() < -1e-9) || !(o.z() > 0)) return {};
    const double s = -o.z() / d.z();
    quad.emplace_back(o.x() + s * d.x(), o.y() + s * d.y());
  }
  return quad;
}

std::vector<int> FootprintGeometry::TagsInFootprint(int i) const {
  const std::vector<Vec2> q = Footprint(i);
  std::vector<int> out;
  if (q.empty()) return out;
  double x0 = q[0].x(), x1 = x0, y0 = q[0].y(), y1 = y0;
  for (const Vec2& p : q) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  }
  const double half = 0.5 * world_.arena.size_m;
  auto bucket = [&](double v) { return std::clamp(static_cast<int>((v + half) / bucket_m_), 0, buckets_ - 1); };
  const std::vector<PhysicsTag>& tags = physics_.tags();
  for (int by = bucket(y0); by <= bucket(y1); ++by) {
    for (int bx = bucket(x0); bx <= bucket(x1); ++bx) {
      for (int k : bucket_tags_[static_cast<std::size_t>(by * buckets_ + bx)]) {
        const PhysicsTag& t = tags[static_cast<std::size_t>(k)];
        if (!t.available) continue;
        // Inside the convex quadrilateral: on the same side of every edge.
        int pos = 0, neg = 0;
        for (int e = 0; e < 4; ++e) {
          const Vec2 a = q[static_cast<std::size_t>(e)], b = q[static_cast<std::size_t>((e + 1) % 4)];
          const double c = (b.x() - a.x()) * (t.p_W.y() - a.y()) - (b.y() - a.y()) * (t.p_W.x() - a.x());
          pos += c > 0;
          neg += c < 0;
        }
        if (pos == 0 || neg == 0) out.push_back(k);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool FootprintGeometry::MayBeInView(int i) const {
  // Any tag (on the floor, carried, delivered or falling) whose box could reach into the
  // view: its centre within the footprint's bounds grown by the tag's half-diagonal and
  // a margin for its height above the floor.
  const std::vector<Vec2> q = Footprint(i);
  if (q.empty()) return false;
  Vec2 lo = q[0], hi = q[0];
  for (const Vec2& p : q) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double m = 0.75 * spec_.tag.size_m + 0.03;
  lo -= Vec2(m, m);
  hi += Vec2(m, m);
  for (const PhysicsTag& t : physics_.tags()) {
    const btVector3& o = t.body->getWorldTransform().getOrigin();
    if (o.x() >= lo.x() && o.x() <= hi.x() && o.y() >= lo.y() && o.y() <= hi.y()) return true;
  }
  return false;
}

}  // namespace formica::physics
