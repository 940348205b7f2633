#include "render/camera.h"

#include <cmath>

namespace formica::render {

double Intrinsics::fx() const { return 0.5 * width / std::tan(0.5 * hfov_rad); }
double Intrinsics::vfov_rad() const { return 2.0 * std::atan(0.5 * height / fx()); }

Eigen::Matrix3d R_CO() {
  // Columns: the optical axes in the link frame. x_O (right) = -y_C, y_O (down) = -z_C, z_O = x_C.
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

Eigen::Matrix3d R_CE() {
  // x_E (right) = -y_C, y_E (up) = z_C, z_E (backwards) = -x_C.
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(2) = -Eigen::Vector3d::UnitX();
  return R;
}

Eigen::Matrix4f ViewMatrix(const Eigen::Isometry3d& X_WC) {
  Eigen::Isometry3d X_WE = X_WC;
  X_WE.linear() = X_WC.linear() * R_CE();
  return X_WE.inverse().matrix().cast<float>();
}

Eigen::Matrix4f ProjectionMatrix(const Intrinsics& K) {
  // Symmetric frustum: x_ndc = fx * x_E / (-z_E) / (w / 2), likewise y.
  const double n = K.near_m, f = K.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * K.fx() / K.width;
  P(1, 1) = 2.0 * K.fx() / K.height;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = -1.0;
  return P.cast<float>();
}

std::optional<Eigen::Vector2d> ProjectToPixel(const CameraView& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = camera.X_WC.inverse() * p_W;
  const Eigen::Vector3d p_O = R_CO().transpose() * p_C;
  if (p_O.z() <= 0) return std::nullopt;
  const double f = camera.K.fx();
  return Eigen::Vector2d(camera.K.cx() + f * p_O.x() / p_O.z(), camera.K.cy() + f * p_O.y() / p_O.z());
}

std::optional<Eigen::Vector3d> PixelToFloor(const CameraView& camera, const Eigen::Vector2d& uv) {
  const double f = camera.K.fx();
  const Eigen::Vector3d d_O((uv.x() - camera.K.cx()) / f, (uv.y() - camera.K.cy()) / f, 1.0);
  const Eigen::Vector3d d_W = camera.X_WC.linear() * (R_CO() * d_O);
  const Eigen::Vector3d o_W = camera.X_WC.translation();
  if (d_W.z() >= -1e-12) return std::nullopt;
  const double s = -o_W.z() / d_W.z();
  if (s <= 0) return std::nullopt;
  return o_W + s * d_W;
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d x = (target - eye).normalized();  // optical axis
  Eigen::Vector3d z = up - up.dot(x) * x;                 // image up
  if (z.norm() < 1e-9) {
    // Looking along `up`: take the world's +y (or +x) as the image's up.
    const Eigen::Vector3d alt = std::abs(x.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    z = alt - alt.dot(x) * x;
  }
  z.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image left
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

}  // namespace formica::render
