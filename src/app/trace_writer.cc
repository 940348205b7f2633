#include "app/trace_writer.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/manifest.h"
#include "core/config.h"
#include "core/csv.h"
#include "core/io.h"

namespace formica::app {

std::string Gzip(const std::string& data) {
  z_stream z{};
  // windowBits 15 + 16: a gzip header and trailer.
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("zlib: deflateInit2 failed");
  }
  std::string out(deflateBound(&z, static_cast<uLong>(data.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  const std::size_t n = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("zlib: deflate did not finish");
  out.resize(n);
  return out;
}

namespace {

// Appends `v` with `decimals` fixed decimals; NaN as an empty cell.
void Fixed(std::string& out, double v, int decimals) {
  if (std::isnan(v)) return;
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  out.append(buf, static_cast<std::size_t>(n));
}
// Appends a time: the shortest text that reads back as the same double.
void Time(std::string& out, double t) {
  if (std::isnan(t)) return;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, t);
  out.append(buf, r.ptr);
}
void Int(std::string& out, long v) { out += std::to_string(v); }

const char* TripName(TripKind k) {
  switch (k) {
    case TripKind::kUninformed: return "uninformed";
    case TripKind::kPheromone: return "pheromone";
    case TripKind::kSiteFidelity: return "site_fidelity";
  }
  return "?";
}

constexpr int kPos = 4, kYaw = 5;  // decimals: 0.1 mm, 10 µrad

std::string RobotsCsv(const TraceLog& t) {
  std::string out = "t_s,robot,x,y,yaw,x_est,y_est,yaw_est,mode,carrying,trip,target_x,target_y,state\n";
  out.reserve(out.size() + t.samples.size() * 96);
  for (const TraceSample& s : t.samples) {
    Time(out, s.t_s), out += ',';
    Int(out, s.robot), out += ',';
    Fixed(out, s.p_W.x(), kPos), out += ',';
    Fixed(out, s.p_W.y(), kPos), out += ',';
    Fixed(out, s.yaw, kYaw), out += ',';
    Fixed(out, s.p_W_est.x(), kPos), out += ',';
    Fixed(out, s.p_W_est.y(), kPos), out += ',';
    Fixed(out, s.yaw_est, kYaw), out += ',';
    out += s.mode, out += ',';
    out += s.carrying ? '1' : '0', out += ',';
    out += TripName(s.trip), out += ',';
    Fixed(out, s.target_W.x(), kPos), out += ',';
    Fixed(out, s.target_W.y(), kPos), out += ',';
    // One line per row: a state's line breaks become spaces.
    std::string state = s.state;
    std::replace(state.begin(), state.end(), '\n', ' ');
    std::replace(state.begin(), state.end(), '\r', ' ');
    out += CsvCell(state);
    out += '\n';
  }
  return out;
}

std::string EventsCsv(const TraceLog& t) {
  std::string out = "t_s,robot,event,x,y,x_est,y_est,tag,value,other\n";
  for (const TraceEvent& e : t.events) {
    Time(out, e.t_s), out += ',';
    Int(out, e.robot), out += ',';
    out += TraceEventName(e.kind), out += ',';
    Fixed(out, e.p_W.x(), kPos), out += ',';
    Fixed(out, e.p_W.y(), kPos), out += ',';
    Fixed(out, e.p_W_est.x(), kPos), out += ',';
    Fixed(out, e.p_W_est.y(), kPos), out += ',';
    if (e.tag >= 0) Int(out, e.tag);
    out += ',';
    if (!std::isnan(e.value)) out += FormatDouble(e.value);
    out += ',';
    if (e.other >= 0) Int(out, e.other);
    out += '\n';
  }
  return out;
}

std::string TagsCsv(const TraceLog& t) {
  std::string out = "tag,x,y,collected_s,robot\n";
  for (std::size_t k = 0; k < t.tags.size(); ++k) {
    const TraceTag& g = t.tags[k];
    Int(out, static_cast<long>(k)), out += ',';
    Fixed(out, g.p_W.x(), kPos), out += ',';
    Fixed(out, g.p_W.y(), kPos), out += ',';
    Time(out, g.collected_s), out += ',';
    if (g.robot >= 0) Int(out, g.robot);
    out += '\n';
  }
  return out;
}

}  // namespace

void WriteTrace(const TraceLog& trace, const std::string& dir, const nlohmann::json& run) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  // The old header first: until the new one is written, the folder holds no trace.
  std::error_code ec;
  fs::remove(fs::path(dir) / "trace.json", ec);

  const std::string robots = RobotsCsv(trace), events = EventsCsv(trace), tags = TagsCsv(trace);
  WriteFileAtomic(dir + "/robots.csv.gz", Gzip(robots));
  WriteFileAtomic(dir + "/events.csv.gz", Gzip(events));
  WriteFileAtomic(dir + "/tags.csv", tags);

  const TraceWorld& w = trace.world;
  nlohmann::json j;
  j["format"] = "formica-trace";
  j["format_version"] = kTraceFormatVersion;
  j["formica"] = FormicaVersion();
  j["run"] = run;
  j["world"] = {{"engine", w.engine},
                {"arena_m", w.arena_m},
                {"cells", w.cells},
                {"nest", {{"x_m", w.nest_W.x()}, {"y_m", w.nest_W.y()}, {"radius_m", w.nest_radius_m}}},
                {"robots", w.robots},
                {"duration_s", w.duration_s},
                {"sample_period_s", w.sample_period_s}};
  long collected = 0;
  for (const TraceTag& t : trace.tags) collected += std::isnan(t.collected_s) ? 0 : 1;
  j["tags"] = {{"count", trace.tags.size()}, {"collected", collected}};
  j["files"] = {
      {"robots", {{"path", "robots.csv.gz"}, {"rows", trace.samples.size()},
                  {"columns",
                   {{"t_s", "s, simulated time of the sample"},
                    {"robot", "robot number, 0.."},
                    {"x", "m, true position in the world frame (origin at the arena's centre, x east, y north)"},
                    {"y", "m"},
                    {"yaw", "rad, true heading, CCW from +x"},
                    {"x_est", "m, the robot's own estimate (the grid: the truth)"},
                    {"y_est", "m"},
                    {"yaw_est", "rad, the robot's heading estimate (the grid: the search heading)"},
                    {"mode", "the engine's mode (grid: travel, search, return, count; physics: travel, search_turn, "
                             "search_move, approach, count, return)"},
                    {"carrying", "1 while it holds a find not yet reported at the nest"},
                    {"trip", "the current trip's kind: uninformed, pheromone, site_fidelity"},
                    {"target_x", "m, the trip's target as the robot drives to it (with the world's travel error)"},
                    {"target_y", "m"},
                    {"state", "the controller's declared state (the CPFA: informed or uninformed), empty if none"}}}}},
      {"events", {{"path", "events.csv.gz"}, {"rows", trace.events.size()},
                  {"columns",
                   {{"t_s", "s"},
                    {"robot", "robot number; -1 for the team (waypoints)"},
                    {"event", "pickup, miss, delivery, neighbours, arrival, travel_give_up, search_give_up, "
                              "nest_fix, robot_collision, fence_collision, waypoint_laid, waypoint_gone, approach_failed"},
                    {"x", "m, the true place (docs/traces.md: per event)"},
                    {"y", "m"},
                    {"x_est", "m, the estimated or recorded place (docs/traces.md: per event)"},
                    {"y_est", "m"},
                    {"tag", "the resource concerned, if any"},
                    {"value", "neighbours: the count; waypoint_laid: the weight"},
                    {"other", "neighbours: the neighbours truly there; robot_collision: the other robot"}}}}},
      {"tags", {{"path", "tags.csv"}, {"rows", trace.tags.size()},
                {"columns",
                 {{"tag", "resource number (the grid: row-major order of their cells; physics: the layout's)"},
                  {"x", "m"},
                  {"y", "m"},
                  {"collected_s", "s, when it was collected (delivered, or read where read collection); empty: never"},
                  {"robot", "who collected it"}}}}}};
  WriteFileAtomic(dir + "/trace.json", j.dump(2) + "\n");
}

}  // namespace formica::app
