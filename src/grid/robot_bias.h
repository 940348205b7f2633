#pragma once
/// @file
/// Each robot's constant dead-reckoning bias in the grid (errors.robot_bias, docs/model.md
/// §3.1c): an odometry scale and a heading offset, drawn once per robot and evaluation. A
/// robot records a place at the nest plus its offset scaled and turned by its bias, and an
/// informed trip of its goes to where its own biased offset is the target.

#include <cmath>

#include "core/geometry.h"
#include "core/random.h"
#include "core/world_spec.h"

namespace formica::grid {

struct RobotBiasFrame {
  double scale = 1.0, cos = 1.0, sin = 0.0;

  /// The scale exp(N(0, scale_sd)), then the offset N(0, heading_sd), from `rng`.
  static RobotBiasFrame Draw(const ErrorSpec::RobotBias& spec, Rng& rng) {
    const double scale = std::exp(rng.Normal(0.0, spec.scale_sd));
    const double turn = rng.Normal(0.0, spec.heading_sd_rad);
    return {scale, std::cos(turn), std::sin(turn)};
  }
  /// Where the robot records the true place `p_W`: nest + scale R(turn) (p − nest).
  Vec2 Recorded(const Vec2& nest_W, const Vec2& p_W) const {
    const Vec2 d = p_W - nest_W;
    return nest_W + scale * Vec2(cos * d.x() - sin * d.y(), sin * d.x() + cos * d.y());
  }
  /// The true place whose recording is `target_W` (the inverse of Recorded).
  Vec2 Reached(const Vec2& nest_W, const Vec2& target_W) const {
    const Vec2 d = (target_W - nest_W) / scale;
    return nest_W + Vec2(cos * d.x() + sin * d.y(), -sin * d.x() + cos * d.y());
  }
};

}  // namespace formica::grid
