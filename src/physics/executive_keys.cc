// The executive's keys (robot.*: speeds, turns, collection, the neighbour count's sweep and
// the drop point), beside executive.cc, which uses them (physics_keys.h).
#include "core/world_spec.h"
#include "physics/physics_keys.h"

namespace formica::physics {

void DeclareExecutiveKeys(PhysicsSchema& s) {
  s.Number("robot.travel_speed_m_s", &PhysicsSpec::travel_speed_m_s, "m/s", Interval::Closed(1e-3, 10),
           "speed on trips out and back");
  s.Number("robot.search_speed_m_s", &PhysicsSpec::search_speed_m_s, "m/s", Interval::Closed(1e-3, 10),
           "speed of search steps");
  s.Number("robot.turn_speed_rad_s", &PhysicsSpec::turn_speed_rad_s, "rad/s", Interval::Closed(1e-3, 50),
           "rate of turns in place");
  s.Number("robot.gripper_reach_m", &PhysicsSpec::gripper_reach_m, "m", Interval::OpenClosed(0, 1),
           "greatest distance from the carry point to a tag it can take");
  s.Number("robot.control_rate_hz", &PhysicsSpec::control_rate_hz, "Hz", Interval::Closed(0.1, 1000),
           "rate of the controller and the sensors");
  s.Number("robot.approach_timeout_s", &PhysicsSpec::approach_timeout_s, "s", Interval::OpenClosed(0, kMaxDurationS),
           "time allowed to reach a seen tag");
  s.Number("robot.beacon_range_m", &PhysicsSpec::beacon_range_m, "m", Interval::Closed(0, kMaxArenaM),
           "range of the nest beacon a returning robot homes on");
  s.Number("robot.heading_gain", &PhysicsSpec::heading_gain, "1/s", Interval::OpenClosed(0, 100),
           "turn rate per radian of heading error while driving");
  s.Number("robot.turn_tolerance_deg", &PhysicsSpec::turn_tolerance_rad, "deg", Interval::Closed(0.01, 180),
           "a turn in place ends when the heading estimate is within this of the wanted heading", kDegree);
  s.Number("robot.search_step_m", &PhysicsSpec::search_step_m, "m", Interval::Closed(0.005, 10),
           "length of one search step")
      .Fallback("the cell size");
  // Collection, the neighbour count's sweep and the drop point (docs/iant-world.md).
  s.Choice("robot.collection", &PhysicsSpec::collection, {{"grip", Collection::kGrip}, {"read", Collection::kRead}},
           "grip: the gripper takes a found tag to the nest, where it counts; read: a tag the detector reports is read "
           "where it lies, counted at its first read by anyone, and stays on the floor");
  s.Choice("robot.old_tags", &PhysicsSpec::pass_over_old_tags, {{"decode", false}, {"pass_over", true}},
           "with robot.collection: read, what a searching robot's detector does with tags read before: decode (as the "
           "lab's robots did; the server answers 'old', the search goes on, and they count in the search's detection "
           "figures) or pass_over (not decoded, nor counted: the controller is told the same, so every result is "
           "identical but the search's detection figures, which then count unread tags only, and the frame and decode "
           "counts; for a GA, the same fitness for less work)");
  s.Choice("robot.search_after_avoid", &PhysicsSpec::search_after_avoid,
           {{"resume", SearchAfterAvoid::kResume}, {"adopt", SearchAfterAvoid::kAdopt}},
           "resume: once an avoidance turn has cleared the way, a searching robot steers back to its search heading; "
           "adopt: it searches on along the heading the turn left it with");
  s.Choice("robot.obstacles_past_goal", &PhysicsSpec::ignore_obstacles_past_goal, {{"avoid", false}, {"ignore", true}},
           "avoid: any obstacle nearer than sensing.range.avoid_distance_m is turned from; ignore: not one farther than "
           "the travel goal or the search step's end (by the estimate)");
  s.Integer("robot.sweep.steps", &PhysicsSpec::sweep_steps, "", 0, 3600,
            "the neighbour count's sweep: this many turns of robot.sweep.step_deg, the detector looking at each stop "
            "(0: one continuous turn)");
  s.Number("robot.sweep.step_deg", &PhysicsSpec::sweep_step_rad, "deg", Interval::OpenClosed(0, 90),
           "turn between two stops of the neighbour count's sweep (robot.sweep.steps > 0); each turn goes the same way "
           "(CCW)",
           kDegree);
  s.Number("robot.drop_radius_m", &PhysicsSpec::drop_radius_m, "m", Interval::Closed(0, kMaxArenaM),
           "a returning robot reports at the point this far from the nest centre on its line to the nest (0: on "
           "entering the nest); needs robot.collection: read");
}

}  // namespace formica::physics
