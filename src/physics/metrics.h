#pragma once
/// @file
/// The tallies of one physics evaluation and the metric list they become (docs/model.md §6):
/// what was collected, the emergent errors (pickup, arrival, site-fidelity return, and
/// the lab's localisation and travel profiles),
/// contacts, the detector's passes and the camera's frames, the neighbour counts, the
/// executive's steps and the robot-seconds spent in each mode; and, apart from them, the
/// CPU time of each phase (benchmarks only). The part that sees an
/// event counts it here (the world its contacts, the detectors their passes and frames,
/// the executive its trips); nothing here decides anything.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error_profile.h"
#include "core/plugin.h"
#include "core/trace.h"
#include "physics/mode.h"

namespace formica::physics {


/// CPU time spent in each phase of an evaluation (for benchmarks; never part of results).
struct PhaseTimes {
  double physics_s = 0, sensing_s = 0, control_s = 0;
  double render_s = 0, detect_s = 0;  ///< camera detector: parts of control_s (the executive polls it)
  double collision_s = 0, solver_s = 0;  ///< Bullet's collision detection and constraint solver: parts of physics_s
};

struct PhysicsMetrics {
  int collected = 0;
  // Executive.
  long pickups = 0, approach_failures = 0, travel_steps = 0, search_steps = 0, redraws = 0, avoid_periods = 0;
  std::array<long, kPhysicsModeCount> mode_periods{};  // robot control periods spent in each PhysicsMode
  // Emergent positional errors (estimate against truth).
  double pickup_err_sum = 0, pickup_err_sq = 0, arrival_err_sum = 0, arrival_err_sq = 0;
  long arrivals = 0, returns = 0;
  double return_err_sq = 0;
  // World: contact onsets.
  long robot_collisions = 0, fence_collisions = 0;
  // Detectors: passes through the view and camera frames.
  long tag_passes = 0, tag_detections = 0, tag_passes_whole = 0, tag_detections_whole = 0;
  long frames_rendered = 0, frames_gated = 0, tags_decoded = 0, decoded_unusable = 0;
  // Neighbour counts.
  long neighbour_counts = 0, neighbours_true = 0, neighbours_counted = 0;
  // Appended after the controller's metrics (AppendProfiles): the passes and detections
  // that fell in neighbour counts (part of tag_passes and tag_detections), and the lab's
  // error profiles.
  long count_tag_passes = 0, count_tag_detections = 0;
  ErrorProfile localisation, travel;
  /// After those: the true arrival point of an informed trip against the true place of the
  /// find its target was recorded for, binned by the find's distance from the nest; the
  /// robot's own find (a return) or another robot's (a recruit).
  ErrorProfile return_error, recruit_error;
  /// Where the parts that count events also record them, when the evaluation is traced
  /// (PhysicsSim::RunTraced); nullptr otherwise. Recording never changes a tally.
  TraceLog* trace = nullptr;

  /// Tallies robot `robot`'s arrival at the end of an informed trip: `at` its true place, `est`
  /// its estimate, `target_W` the target it drove to; `own_site` the true place of its last
  /// delivered find when the trip is a site-fidelity one with a find (else nullptr), `find`
  /// the delivered find the target was recorded for (else nullptr).
  void AddArrival(int robot, const Vec2& at, const Vec2& est, const Vec2& target_W, const Vec2& nest_W,
                  const Vec2* own_site, const FindPlaces::Find* find);
  /// Counts a control period of a robot in mode `m`.
  void CountMode(PhysicsMode m) { ++mode_periods[static_cast<std::size_t>(m)]; }
  /// The metric list of an evaluation (fixed order), for `control_rate_hz` and `simulated_s`.
  Metrics List(double control_rate_hz, double simulated_s) const;
  /// Appends the tallies kept apart from List: count passes and the error profiles (after
  /// the controller's own metrics, so every earlier metric keeps its place).
  void AppendProfiles(Metrics& out) const;
};

}  // namespace formica::physics
