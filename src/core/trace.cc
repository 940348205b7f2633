#include "core/trace.h"

#include <algorithm>

namespace formica {

const char* TraceEventName(TraceEventKind kind) {
  switch (kind) {
    case TraceEventKind::kPickup: return "pickup";
    case TraceEventKind::kMiss: return "miss";
    case TraceEventKind::kDelivery: return "delivery";
    case TraceEventKind::kNeighbours: return "neighbours";
    case TraceEventKind::kArrival: return "arrival";
    case TraceEventKind::kTravelGiveUp: return "travel_give_up";
    case TraceEventKind::kSearchGiveUp: return "search_give_up";
    case TraceEventKind::kNestFix: return "nest_fix";
    case TraceEventKind::kRobotCollision: return "robot_collision";
    case TraceEventKind::kFenceCollision: return "fence_collision";
    case TraceEventKind::kWaypointLaid: return "waypoint_laid";
    case TraceEventKind::kWaypointGone: return "waypoint_gone";
    case TraceEventKind::kApproachFailed: return "approach_failed";
  }
  return "?";
}

void TraceLog::Collected(int tag, double t_s, int robot) {
  if (tag < 0 || tag >= static_cast<int>(tags.size())) return;
  TraceTag& t = tags[static_cast<std::size_t>(tag)];
  if (!std::isnan(t.collected_s)) return;
  t.collected_s = t_s;
  t.robot = robot;
}

void TraceLog::Marks(double t_s, const std::vector<TraceMark>& marks) {
  auto same = [](const TraceMark& a, const TraceMark& b) { return a.laid_s == b.laid_s && a.p_W == b.p_W; };
  auto in = [&](const TraceMark& m, const std::vector<TraceMark>& set) {
    return std::any_of(set.begin(), set.end(), [&](const TraceMark& o) { return same(m, o); });
  };
  for (const TraceMark& old : marks_) {
    if (!in(old, marks)) Event(t_s, -1, TraceEventKind::kWaypointGone, old.p_W);
  }
  for (const TraceMark& m : marks) {
    if (!in(m, marks_)) Event(m.laid_s, -1, TraceEventKind::kWaypointLaid, m.p_W, Vec2(NAN, NAN), -1, m.weight);
  }
  marks_ = marks;
}

}  // namespace formica
