#pragma once
/// @file
/// Cameras and the one frame convention between the world, the camera link,
/// OpenGL and the image (DESIGN: "the conversion between Bullet, OpenGL and world
/// frames lives in one file"; Bullet <-> Eigen is src/physics/frames.h).
///
/// - World W: z up, floor at z = 0, metres.
/// - Camera link C (URDF, ROS camera-link convention): +x the optical axis, +y the
///   image's left, +z the image's up.
/// - Optical frame O (OpenCV, and the tag detector's pose): +z the optical axis,
///   +x the image's right, +y the image's down.
/// - OpenGL eye frame E: -z the optical axis, +x right, +y up.
/// - Image: pixel (u, v) with u to the right and v down from the top-left corner;
///   pixel (i, j) covers [i, i+1) x [j, j+1), its centre at (i + 0.5, j + 0.5).
///   Images are stored row 0 at the top (PNG, video, detector); OpenGL reads rows
///   bottom up, and the renderer flips them.
/// - A pinhole with square pixels and the principal point at the image centre.

#include <Eigen/Geometry>
#include <optional>

namespace formica::render {

/// Pinhole intrinsics of a width x height image with horizontal field of view hfov.
struct Intrinsics {
  int width = 160, height = 120;
  double hfov_rad = 1.0821;  ///< 62 degrees
  double near_m = 0.01, far_m = 100.0;

  double fx() const;  ///< focal length in pixels (= fy)
  double cx() const { return 0.5 * width; }
  double cy() const { return 0.5 * height; }
  double vfov_rad() const;
};

/// A camera: where it is (its link frame in W) and its intrinsics.
struct CameraView {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  Intrinsics K;
};

/// Rotation taking optical-frame coordinates to camera-link coordinates.
Eigen::Matrix3d R_CO();
/// Rotation taking OpenGL-eye coordinates to camera-link coordinates.
Eigen::Matrix3d R_CE();

/// OpenGL view matrix (world to eye) of a camera.
Eigen::Matrix4f ViewMatrix(const Eigen::Isometry3d& X_WC);
/// OpenGL projection matrix of a pinhole (clip space, depth -1..1).
Eigen::Matrix4f ProjectionMatrix(const Intrinsics& K);

/// Where a world point appears in the image (u, v in pixels), or nothing if it lies
/// behind the camera.
std::optional<Eigen::Vector2d> ProjectToPixel(const CameraView& camera, const Eigen::Vector3d& p_W);

/// The floor point (z = 0) seen at pixel (u, v), or nothing if that ray misses the floor.
std::optional<Eigen::Vector3d> PixelToFloor(const CameraView& camera, const Eigen::Vector2d& uv);

/// A camera at `eye` looking at `target` with the image's up as close to `up` as the
/// view allows (for overview and follow cameras).
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace formica::render
