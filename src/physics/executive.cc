// The executive: the CPFA's intents as wheel commands (see executive.h).
#include "physics/executive.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/frames.h"
#include "physics/metrics.h"
#include "physics/motors.h"
#include "physics/physics_world.h"
#include "physics/sensors/detector.h"
#include "physics/sensors/localiser.h"
#include "physics/sensors/range_sensor.h"
#include "physics/sensors/tag_sensing.h"

namespace formica::physics {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// Heading error above which a travelling robot stops and turns in place, rad.
constexpr double kTurnInPlace = 0.6;
// Time an avoiding robot drives straight once its way is clear, s.
constexpr double kAvoidHold = 1.0;
// Clearance between the robot's footprint and the arena's edge that a search
// step's destination and a travel target keep, m (TeamContext::search_edge_margin_m).
constexpr double kWallClearanceM = 0.05;

}  // namespace

Executive::Executive(const WorldSpec& world, const PhysicsSpec& spec, const RobotPlan& plan, PhysicsWorld& physics,
                     Motors& motors, Localiser& localiser, RangeSensor& range, TagSensing& sensing, TeamController& team,
                     PhysicsMetrics& metrics, const long& period, std::uint64_t behaviour_seed)
    : world_(world),
      spec_(spec),
      plan_(plan),
      physics_(physics),
      motors_(motors),
      localiser_(localiser),
      range_(range),
      sensing_(sensing),
      team_(team),
      metrics_(metrics),
      period_(period),
      cell_m_(world.arena.cell_m()),
      step_m_(SearchStepM(world, spec)),
      // Dead reckoning sums whole periods of the commanded speed: a step of 5 periods must
      // not wait for a sixth over the last bit's rounding (encoders' sums are left as they were).
      step_done_m_(spec.localisation == Localisation::kDeadReckoning ? step_m_ * (1 - 1e-9) : step_m_),
      nest_W_(world.arena.CellToWorld(world.arena.nest)),
      robots_(static_cast<std::size_t>(world.robots)) {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    motion_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kMotion, i));
    noise_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kSensorNoise, i));
    robots_[i].search.heading = WrapAngle(motion_[i].Uniform(0.0, kTwoPi));
  }
  const int bins = ProfileBins(world.arena.size_m, nest_W_);
  metrics_.localisation.bins.resize(static_cast<std::size_t>(bins));
  metrics_.travel.bins.resize(static_cast<std::size_t>(bins));
  metrics_.return_error.bins.resize(static_cast<std::size_t>(bins));
  metrics_.recruit_error.bins.resize(static_cast<std::size_t>(bins));
}

Vec2 Executive::TruePlace(int i) const {
  const Eigen::Vector3d p = physics_.RootPose(i).translation();
  return Vec2(p.x(), p.y());
}

double Executive::time_s() const { return static_cast<double>(period_) / spec_.control_rate_hz; }

double Executive::ArenaHalfInner() const {
  return 0.5 * world_.arena.size_m - plan_.radius_m - kWallClearanceM;  // as EdgeMarginM, in this order (bits)
}

double Executive::EdgeMarginM(const RobotPlan& plan) { return plan.radius_m + kWallClearanceM; }

double Executive::SearchStepM(const WorldSpec& world, const PhysicsSpec& spec) {
  return spec.search_step_m > 0 ? spec.search_step_m : world.arena.cell_m();
}

Observation Executive::Observe(int i) const {
  const ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  Observation o;
  o.time_s = time_s();
  o.p_WR_est = localiser_.estimate(i).p_W;
  o.at_nest = physics_.InNest(i) || !r.began;
  o.heading_est_rad = r.search.heading;
  return o;
}

void Executive::AddTravelled(int i, double wheel_distance_m) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  r.travel.travelled += std::fabs(wheel_distance_m);
  r.search.step_travelled += wheel_distance_m;
}

void Executive::Script(int i, double left_rad_s, double right_rad_s) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  r.mode = PhysicsMode::kScripted;
  r.began = true;
  r.script_left = left_rad_s;
  r.script_right = right_rad_s;
}

void Executive::SendTo(int i, Vec2 target_W, TripKind kind) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  r.began = true;
  Trip trip;
  trip.kind = kind;
  trip.target_W = target_W;
  StartTrip(i, trip);
}

void Executive::Drive(int i, double v, double omega) {
  const ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  const double half_track = 0.5 * plan_.track_m;
  double wl = (v - omega * half_track) / plan_.wheel_radius_m;
  double wr = (v + omega * half_track) / plan_.wheel_radius_m;
  if (r.mode == PhysicsMode::kScripted) {
    wl = r.script_left;
    wr = r.script_right;
  }
  // Keep the ratio (the path's curvature) when a wheel would pass its limit.
  const double scale = std::max({1.0, std::fabs(wl) / plan_.left_max_speed, std::fabs(wr) / plan_.right_max_speed});
  motors_.Command(i, wl / scale, wr / scale, time_s());
}

void Executive::SteerTo(int i, Vec2 goal_W, double speed) {
  const PoseEstimate& est = localiser_.estimate(i);
  const Vec2 to = goal_W - est.p_W;
  const double err = WrapAngle(std::atan2(to.y(), to.x()) - est.yaw);
  if (std::fabs(err) > kTurnInPlace) {
    Drive(i, 0, std::copysign(spec_.turn_speed_rad_s, err));
    return;
  }
  const double v = std::min(speed, to.norm() * spec_.control_rate_hz);
  Drive(i, v, std::clamp(spec_.heading_gain * err, -spec_.turn_speed_rad_s, spec_.turn_speed_rad_s));
}

bool Executive::Avoid(int i, double goal_m) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  const std::array<double, 3> reading = range_.Readings(i);
  const double nearest = std::min({reading[0], reading[1], reading[2]});
  if (nearest >= spec_.avoid_distance_m) return false;
  // An obstacle beyond the goal is not in the way (robot.obstacles_past_goal: ignore).
  if (spec_.ignore_obstacles_past_goal && nearest > goal_m) return false;
  ++metrics_.avoid_periods;
  // Turn in place away from the nearer side (right on a tie), then hold the new heading.
  const double dir = reading[0] < reading[2] ? -1.0 : (reading[2] < reading[0] ? 1.0 : -1.0);
  Drive(i, 0, dir * spec_.turn_speed_rad_s);
  r.avoid_hold_s = kAvoidHold;
  return true;
}

void Executive::Travel(int i, Vec2 goal_W, double speed) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  if (Avoid(i, (goal_W - localiser_.estimate(i).p_W).norm())) return;
  if (r.avoid_hold_s > 0) {
    r.avoid_hold_s -= 1.0 / spec_.control_rate_hz;
    Drive(i, speed, 0);
    return;
  }
  SteerTo(i, goal_W, speed);
}

void Executive::StartTrip(int i, const Trip& trip) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  if (!std::isfinite(trip.target_W.x()) || !std::isfinite(trip.target_W.y())) {
    throw std::runtime_error("controller '" + world_.controller_id + "' sent robot " + std::to_string(i) +
                             " to a point that is not finite (" + std::to_string(trip.target_W.x()) + ", " +
                             std::to_string(trip.target_W.y()) + ")");
  }
  r.travel.kind = trip.kind;
  r.travel.give_up = trip.give_up;
  const FindPlaces::Find* find = trip.kind != TripKind::kUninformed ? finds_.At(trip.target_W) : nullptr;
  r.travel.to_find = find != nullptr;
  if (find) r.travel.find = *find;
  Vec2 target = trip.target_W;
  // Injected positional error on the way out: pheromone and site-fidelity targets only.
  const double sigma_m = world_.errors.positional_sigma_cells * cell_m_;
  if (trip.kind != TripKind::kUninformed && sigma_m > 0) {
    Rng& rng = noise_[static_cast<std::size_t>(i)];
    const double dx = rng.Normal(0.0, sigma_m);
    const double dy = rng.Normal(0.0, sigma_m);
    target += Vec2(dx, dy);
  }
  const double lim = ArenaHalfInner();
  r.travel.target_W = Vec2(std::clamp(target.x(), -lim, lim), std::clamp(target.y(), -lim, lim));
  r.mode = PhysicsMode::kDeparting;
  r.travel.travelled = 0;
}

void Executive::BeginSearchStep(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  const SearchAction a = team_.SearchStep(i, Observe(i));
  if (a.give_up) {
    r.mode = PhysicsMode::kReturning;
    sensing_.Forget(i);
    if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kSearchGiveUp, TruePlace(i), localiser_.estimate(i).p_W);
    return;
  }
  if (a.turn) r.search.heading = WrapAngle(r.search.heading + a.turn_rad);
  r.search.step_moves = a.move;
  if (!a.move) {
    // A turn alone: turn in place to the new heading (the camera sees what it sees on
    // the way); the next step is due when the turn is done, no redraw, no step counted.
    r.mode = PhysicsMode::kSearchTurn;
    return;
  }
  // A step that would leave the arena: a fresh heading, as in the grid.
  const double lim = ArenaHalfInner();
  const Vec2 p_est = localiser_.estimate(i).p_W;
  for (int tries = 0; tries < 64; ++tries) {
    const Vec2 dest = p_est + step_m_ * Vec2(std::cos(r.search.heading), std::sin(r.search.heading));
    if (std::fabs(dest.x()) <= lim && std::fabs(dest.y()) <= lim) break;
    r.search.heading = WrapAngle(motion_[static_cast<std::size_t>(i)].Uniform(0.0, kTwoPi));
    ++metrics_.redraws;
  }
  r.search.step_travelled = 0;
  r.search.avoided = false;
  ++metrics_.search_steps;
  r.mode = std::fabs(WrapAngle(r.search.heading - localiser_.estimate(i).yaw)) > spec_.turn_tolerance_rad
               ? PhysicsMode::kSearchTurn
               : PhysicsMode::kSearchMove;
}

void Executive::Deliver(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  NestVisit visit;
  visit.carrying = physics_.robot(i).carrying || r.find.holding_read;
  if (visit.carrying) {
    const int tag = r.find.holding_read ? r.find.read_tag : physics_.robot(i).tag;
    if (r.find.holding_read) {
      r.find.holding_read = false;  // read collection: counted at the read, the tag never moved
    } else {
      physics_.Release(i);
      ++metrics_.collected;
      if (metrics_.trace) metrics_.trace->Collected(tag, time_s(), i);
    }
    // The lab's localisation profile: where the robot believes its find lies against where
    // it lay, binned by the find's distance from the nest (before any injected error).
    metrics_.localisation.Add((r.find.found_true - nest_W_).norm(), r.find.found_est - r.find.found_true);
    r.find.last_find_true = r.find.found_true;
    r.find.has_find = true;
    visit.neighbours = r.count.neighbours;
    Vec2 found = r.find.found_est;
    const double sigma_m = world_.errors.positional_sigma_cells * cell_m_;
    if (sigma_m > 0) {
      Rng& rng = noise_[static_cast<std::size_t>(i)];
      const double dx = rng.Normal(0.0, sigma_m);
      const double dy = rng.Normal(0.0, sigma_m);
      found += Vec2(dx, dy);
    }
    const double half = 0.5 * world_.arena.size_m;
    visit.found_W_est = Vec2(std::clamp(found.x(), -half, half), std::clamp(found.y(), -half, half));
    finds_.Record(visit.found_W_est, r.find.found_true, i);
    if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kDelivery, r.find.found_true, visit.found_W_est, tag);
  }
  if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kNestFix, TruePlace(i), localiser_.estimate(i).p_W);
  localiser_.AtNest(i);
  Observation o = Observe(i);
  if (spec_.drop_radius_m > 0) o.at_nest = true;  // reporting at the drop point
  StartTrip(i, team_.AtNest(i, o, visit));
}

void Executive::Control(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  if (!r.began) {
    r.began = true;
    StartTrip(i, team_.Begin(i, Observe(i)));
  }
  switch (r.mode) {
    case PhysicsMode::kScripted: Drive(i, 0, 0); return;
    case PhysicsMode::kDeparting: {
      const Vec2 p_est = localiser_.estimate(i).p_W;
      if ((r.travel.target_W - p_est).norm() <= 0.5 * cell_m_) {
        if (r.travel.kind != TripKind::kUninformed) {
          const Vec2 at = TruePlace(i);
          const bool own_site = r.travel.kind == TripKind::kSiteFidelity && r.find.has_find;
          metrics_.AddArrival(i, at, p_est, r.travel.target_W, nest_W_, own_site ? &r.find.last_find_true : nullptr,
                              r.travel.to_find ? &r.travel.find : nullptr);
          if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kArrival, at, r.travel.target_W);
        }
        team_.Arrived(i, Observe(i));
        BeginSearchStep(i);
        break;
      }
      bool gave_up = false;
      while (r.travel.travelled >= cell_m_ && !gave_up) {
        r.travel.travelled -= cell_m_;
        ++metrics_.travel_steps;
        gave_up = TravelGivesUp(team_, r.travel.give_up, i, [&] { return Observe(i); });
      }
      if (gave_up) {
        if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kTravelGiveUp, TruePlace(i), localiser_.estimate(i).p_W);
        BeginSearchStep(i);
        break;
      }
      Travel(i, r.travel.target_W, spec_.travel_speed_m_s);
      return;
    }
    case PhysicsMode::kReturning: {
      if (spec_.drop_radius_m > 0) {
        ReturnToDrop(i);
        return;
      }
      if (physics_.InNest(i)) {
        Deliver(i);
        Control(i);  // the new trip's first command
        return;
      }
      const PoseEstimate& est = localiser_.estimate(i);
      Vec2 goal = nest_W_;
      const Eigen::Isometry3d X = physics_.RootPose(i);
      const Vec2 p(X.translation().x(), X.translation().y());
      if ((p - nest_W_).norm() <= spec_.beacon_range_m) {
        // The beacon gives the nest's bearing relative to the robot, read in the compass frame.
        goal = est.p_W + BeaconToNest(i, X);
      }
      Travel(i, goal, spec_.travel_speed_m_s);
      return;
    }
    default: break;
  }

  // Searching, approaching and counting (a departure that just ended goes on here).
  switch (r.mode) {
    case PhysicsMode::kSearchTurn:
    case PhysicsMode::kSearchMove: Search(i); return;
    case PhysicsMode::kApproaching: Approach(i); return;
    case PhysicsMode::kCounting: Count(i); return;
    default: return;
  }
}

void Executive::Search(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  if (r.mode == PhysicsMode::kSearchMove && (r.search.step_travelled >= step_done_m_ || !r.search.step_moves)) {
    BeginSearchStep(i);
    if (r.mode == PhysicsMode::kReturning) {
      Control(i);
      return;
    }
  }
  const std::vector<Sighting> seen =
      sensing_.Sightings(i, period_, spec_.pass_over_old_tags ? Wanted::kUnread : Wanted::kAny);
  if (!seen.empty() && spec_.collection == Collection::kRead) {
    if (Read(i, seen)) return;
    // Only tags read before ("old"): nothing happens, the search goes on.
  } else if (!seen.empty()) {
    // Approach the seen tag nearest the gripper, at its position measured from the robot.
    const Vec2 carry_R(plan_.X_RCarry.translation().x(), plan_.X_RCarry.translation().y());
    Sighting best = seen[0];
    double best_d = INFINITY;
    for (const Sighting& k : seen) {
      const double dk = (k.p_R - carry_R).norm();
      if (dk < best_d) best_d = dk, best = k;
    }
    const PoseEstimate& est = localiser_.estimate(i);
    r.approach.tag = best.tag;
    r.approach.tag_est = est.p_W + Eigen::Rotation2Dd(est.yaw) * best.p_R;
    r.approach.elapsed_s = 0;
    r.mode = PhysicsMode::kApproaching;
    sensing_.Forget(i);
    Control(i);
    return;
  }
  if (r.mode == PhysicsMode::kSearchTurn) {
    const double err = WrapAngle(r.search.heading - localiser_.estimate(i).yaw);
    if (std::fabs(err) <= spec_.turn_tolerance_rad) {
      r.mode = PhysicsMode::kSearchMove;
      if (!r.search.step_moves) {
        // A turn alone is done: the next step is due at the next control period.
        Drive(i, 0, 0);
        return;
      }
    } else {
      Drive(i, 0, std::copysign(std::min(spec_.turn_speed_rad_s, std::fabs(err) * spec_.control_rate_hz), err));
      return;
    }
  }
  if (Avoid(i, step_m_ - r.search.step_travelled)) {
    r.search.avoided = true;
    return;
  }
  if (r.search.avoided) {
    r.search.avoided = false;
    // The turn cleared the way: search on along the heading it left (adopt), or steer back.
    if (spec_.search_after_avoid == SearchAfterAvoid::kAdopt) r.search.heading = localiser_.estimate(i).yaw;
  }
  const double err = WrapAngle(r.search.heading - localiser_.estimate(i).yaw);
  Drive(i, spec_.search_speed_m_s, std::clamp(spec_.heading_gain * err, -spec_.turn_speed_rad_s, spec_.turn_speed_rad_s));
}

void Executive::Approach(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  const PhysicsTag& t = physics_.tags()[static_cast<std::size_t>(r.approach.tag)];
  const PoseEstimate& est = localiser_.estimate(i);
  const Eigen::Vector3d c = physics_.CarryPose(i).translation();
  if (t.available && (t.p_W - Vec2(c.x(), c.y())).norm() <= spec_.gripper_reach_m) {
    // Picked up: the emergent positional error is measured here.
    const Eigen::Vector3d p = physics_.RootPose(i).translation();
    const double e = (Vec2(p.x(), p.y()) - est.p_W).norm();
    metrics_.pickup_err_sum += e;
    metrics_.pickup_err_sq += e * e;
    ++metrics_.pickups;
    const Vec2 carry_R(plan_.X_RCarry.translation().x(), plan_.X_RCarry.translation().y());
    r.find.found_est = est.p_W + Eigen::Rotation2Dd(est.yaw) * carry_R;
    r.find.found_true = Vec2(c.x(), c.y());
    const int k = r.approach.tag;
    if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kPickup, t.p_W, r.find.found_est, k);
    r.approach.tag = -1;
    physics_.Attach(i, k);
    BeginCount(i);
    return;
  }
  r.approach.elapsed_s += 1.0 / spec_.control_rate_hz;
  if (!t.available || r.approach.elapsed_s > spec_.approach_timeout_s) {
    ++metrics_.approach_failures;
    if (metrics_.trace) metrics_.trace->Event(time_s(), i, TraceEventKind::kApproachFailed, t.p_W, r.approach.tag_est, r.approach.tag);
    r.approach.tag = -1;
    r.mode = PhysicsMode::kSearchMove;
    Drive(i, 0, 0);
    return;
  }
  const Vec2 rel = r.approach.tag_est - est.p_W;
  const double reach_x = plan_.X_RCarry.translation().x();
  if (rel.norm() < reach_x - 0.5 * spec_.gripper_reach_m) {
    // The tag is between the wheels and the gripper: back off first.
    Drive(i, -spec_.search_speed_m_s, 0);
    return;
  }
  const double err = WrapAngle(std::atan2(rel.y(), rel.x()) - est.yaw);
  if (std::fabs(err) > 0.3) {
    Drive(i, 0, std::copysign(std::min(spec_.turn_speed_rad_s, std::fabs(err) * spec_.control_rate_hz), err));
    return;
  }
  const double v = std::clamp((rel.norm() - reach_x) * spec_.control_rate_hz, 0.02, spec_.search_speed_m_s);
  Drive(i, v, std::clamp(spec_.heading_gain * err, -spec_.turn_speed_rad_s, spec_.turn_speed_rad_s));
}

bool Executive::Read(int i, const std::vector<Sighting>& seen) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  // The new tags among those reported (never read by anyone: the lab's server answers
  // "new"); the one nearest the carry point is read, as a gripper would take it.
  const Vec2 carry_R(plan_.X_RCarry.translation().x(), plan_.X_RCarry.translation().y());
  const std::vector<PhysicsTag>& tags = physics_.tags();
  const Sighting* best = nullptr;
  double best_d = INFINITY;
  for (const Sighting& k : seen) {
    if (tags[static_cast<std::size_t>(k.tag)].read) continue;
    const double dk = (k.p_R - carry_R).norm();
    if (dk < best_d) best_d = dk, best = &k;
  }
  if (best == nullptr) return false;
  // Counted once, ever, here at the read; the tag stays where it lies. The robot stops
  // where it is (no approach) and counts its neighbours from there.
  physics_.MarkRead(best->tag);
  ++metrics_.collected;
  const PoseEstimate& est = localiser_.estimate(i);
  const Eigen::Vector3d p = physics_.RootPose(i).translation();
  const double e = (Vec2(p.x(), p.y()) - est.p_W).norm();
  metrics_.pickup_err_sum += e;
  metrics_.pickup_err_sq += e * e;
  ++metrics_.pickups;
  r.find.found_est = est.p_W + Eigen::Rotation2Dd(est.yaw) * best->p_R;
  r.find.found_true = tags[static_cast<std::size_t>(best->tag)].p_W;
  r.find.read_tag = best->tag;
  r.find.holding_read = true;
  if (metrics_.trace) {
    metrics_.trace->Event(time_s(), i, TraceEventKind::kPickup, r.find.found_true, r.find.found_est, best->tag);
    metrics_.trace->Collected(best->tag, time_s(), i);
  }
  BeginCount(i);
  return true;
}

void Executive::BeginCount(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  r.mode = PhysicsMode::kCounting;
  r.count.turned = 0;
  r.count.counted.clear();
  r.count.counted_true.clear();
  r.count.sweep_start_yaw = localiser_.estimate(i).yaw;
  r.count.sweep_stops = 0;
  r.count.sweep_stopped = false;
  sensing_.Forget(i);
  Control(i);
}

void Executive::Look(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  // The distinct tags the detector reports, and those truly in view (by geometry), the
  // tag just read left out of both; the passes of a count are tallied apart from the search's.
  const long passes = metrics_.tag_passes, detections = metrics_.tag_detections;
  for (const Sighting& s : sensing_.Sightings(i, period_, Wanted::kAny)) {
    if (s.tag == r.find.read_tag) continue;
    if (std::find(r.count.counted.begin(), r.count.counted.end(), s.tag) == r.count.counted.end()) r.count.counted.push_back(s.tag);
  }
  for (const InView& e : sensing_.in_view(i)) {
    if (e.tag == r.find.read_tag) continue;
    if (std::find(r.count.counted_true.begin(), r.count.counted_true.end(), e.tag) == r.count.counted_true.end()) r.count.counted_true.push_back(e.tag);
  }
  metrics_.count_tag_passes += metrics_.tag_passes - passes;
  metrics_.count_tag_detections += metrics_.tag_detections - detections;
}

void Executive::Count(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  if (spec_.sweep_steps > 0) {
    Sweep(i);
    return;
  }
  Look(i);
  r.count.turned += std::fabs(localiser_.estimate(i).dyaw);
  if (r.count.turned >= kTwoPi) {
    EndCount(i);
    return;
  }
  Drive(i, 0, spec_.turn_speed_rad_s);
}

void Executive::Sweep(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  if (r.count.sweep_stopped) {
    // At a stop: the detector looks once its frame is due, then the next turn begins.
    if (!sensing_.FrameDue(period_)) {
      Drive(i, 0, 0);
      return;
    }
    Look(i);
    r.count.sweep_stopped = false;
    if (++r.count.sweep_stops >= spec_.sweep_steps) {
      EndCount(i);
      return;
    }
  }
  // Turn to the next stop's heading, counted from where the sweep began (by the compass
  // estimate, so the stops' errors do not add up), slowing as it nears it.
  const double goal = r.count.sweep_start_yaw + static_cast<double>(r.count.sweep_stops + 1) * spec_.sweep_step_rad;
  const double err = WrapAngle(goal - localiser_.estimate(i).yaw);
  if (std::fabs(err) <= spec_.turn_tolerance_rad) {
    r.count.sweep_stopped = true;  // stop here; look in the next period, at rest
    Drive(i, 0, 0);
    return;
  }
  Drive(i, 0, std::copysign(std::min(spec_.turn_speed_rad_s, std::fabs(err) * spec_.control_rate_hz), err));
}

void Executive::EndCount(int i) {
  ExecutiveState& r = robots_[static_cast<std::size_t>(i)];
  r.count.neighbours = static_cast<int>(r.count.counted.size());
  ++metrics_.neighbour_counts;
  metrics_.neighbours_true += static_cast<long>(r.count.counted_true.size());
  metrics_.neighbours_counted += r.count.neighbours;
  if (metrics_.trace) {
    metrics_.trace->Event(time_s(), i, TraceEventKind::kNeighbours, r.find.found_true, r.find.found_est,
                          r.find.read_tag >= 0 && r.find.holding_read ? r.find.read_tag : physics_.robot(i).tag, r.count.neighbours,
                          static_cast<int>(r.count.counted_true.size()));
  }
  sensing_.Forget(i);
  team_.PickedUp(i, Observe(i), r.count.neighbours);
  r.mode = PhysicsMode::kReturning;
  Control(i);
}

Vec2 Executive::BeaconToNest(int i, const Eigen::Isometry3d& X_WR) const {
  // The beacon gives the nest's bearing relative to the robot, read in the compass frame.
  const PoseEstimate& est = localiser_.estimate(i);
  const double rot = est.yaw - Yaw(X_WR);
  return Eigen::Rotation2Dd(rot) * (nest_W_ - Vec2(X_WR.translation().x(), X_WR.translation().y()));
}

void Executive::ReturnToDrop(int i) {
  // The drop point: robot.drop_radius_m from the nest centre on the robot's line to it.
  // The nest's centre relative to the robot comes from the beacon within its range, else
  // from the estimate; the robot reports once it is within half a cell of the drop
  // radius (at once if it is already inside it) and never enters the nest.
  const PoseEstimate& est = localiser_.estimate(i);
  const Eigen::Isometry3d X = physics_.RootPose(i);
  const Vec2 p(X.translation().x(), X.translation().y());
  const Vec2 to_nest = (p - nest_W_).norm() <= spec_.beacon_range_m ? BeaconToNest(i, X) : Vec2(nest_W_ - est.p_W);
  const double d = to_nest.norm();
  if (d <= spec_.drop_radius_m + 0.5 * cell_m_) {
    Deliver(i);
    Control(i);  // the new trip's first command
    return;
  }
  Travel(i, est.p_W + (1 - spec_.drop_radius_m / d) * to_nest, spec_.travel_speed_m_s);
}

}  // namespace formica::physics
