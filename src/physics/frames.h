#pragma once
/// @file
/// The one place where frames meet Bullet: conversions between Eigen poses in the
/// world frame W (x east, y north, z up, metres; origin at the arena's centre, the
/// floor at z = 0) and Bullet's btTransform, which uses the same axes and units.
/// The renderer's OpenGL and image conventions live in src/render/camera.h.

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <LinearMath/btTransform.h>

namespace formica::physics {

inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline btMatrix3x3 ToBt(const Eigen::Matrix3d& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
}
inline Eigen::Matrix3d FromBt(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  }
  return r;
}

inline btTransform ToBt(const Eigen::Isometry3d& X) { return btTransform(ToBt(Eigen::Matrix3d(X.linear())), ToBt(Eigen::Vector3d(X.translation()))); }
inline Eigen::Isometry3d FromBt(const btTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = FromBt(t.getBasis());
  X.translation() = FromBt(t.getOrigin());
  return X;
}

/// An angle wrapped to [-pi, pi], rad.
inline double WrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

/// Heading (yaw about W's z) of a frame's x axis projected on the floor, in (-pi, pi].
inline double Yaw(const Eigen::Isometry3d& X_WF) {
  const Eigen::Vector3d x = X_WF.linear().col(0);
  return std::atan2(x.y(), x.x());
}

/// A pose on the floor: position (x, y, z) and yaw.
inline Eigen::Isometry3d PlanarPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

}  // namespace formica::physics
