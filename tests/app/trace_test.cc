// Traces (core/trace.h, app/trace_writer.h, `formica evaluate --trace`): a trace never
// changes a result, holds every robot at every sample and the events that make the
// result, and is written so that a reader finds it whole or not at all.
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_support.h"
#include "app/trace_writer.h"
#include "core/engine.h"
#include "core/world_spec.h"
#include "tests/test_worlds.h"

namespace formica {
namespace {

using testing::RunFormica;
using testing::Scratch;
using testing::Slurp;
using testing::TestRegistry;

const std::string kSrc = FORMICA_SOURCE_DIR;

WorldSpec Load(const std::string& world, const std::vector<std::string>& sets) {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
  return LoadWorldFile(kSrc + "/worlds/" + world, o, TestRegistry());
}

Genome Params(const WorldSpec& w, const std::string& file) {
  return LoadGenomeFile(kSrc + "/worlds/params/" + file, w.controller->parameters(), w.controller_id);
}

// Two results equal bit for bit (every metric's bits, in order).
void ExpectSameResult(const EvaluationResult& a, const EvaluationResult& b) {
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.collected, b.collected);
  EXPECT_EQ(a.failure, b.failure);
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (std::size_t i = 0; i < a.metrics.size(); ++i) {
    EXPECT_EQ(a.metrics[i].name, b.metrics[i].name);
    EXPECT_EQ(0, std::memcmp(&a.metrics[i].value, &b.metrics[i].value, sizeof(double))) << a.metrics[i].name;
  }
}

int Count(const TraceLog& t, TraceEventKind k) {
  int n = 0;
  for (const TraceEvent& e : t.events) n += e.kind == k;
  return n;
}

// What every trace must hold, whatever the engine: a sample of every robot at t = 0 and
// at every sample period to the end, in order, inside the arena; one delivery per
// resource delivered; the tags collected are the result's.
void ExpectWholeTrace(const TraceLog& t, const WorldSpec& w, const EvaluationResult& r, bool read_collection) {
  const double period = t.world.sample_period_s;
  ASSERT_GT(period, 0);
  const long samples = std::lround(w.duration_s / period) + 1;
  ASSERT_EQ(t.samples.size(), static_cast<std::size_t>(samples * w.robots));
  const double half = 0.5 * w.arena.size_m;
  for (std::size_t k = 0; k < t.samples.size(); ++k) {
    const TraceSample& s = t.samples[k];
    ASSERT_EQ(s.robot, static_cast<int>(k % static_cast<std::size_t>(w.robots)));
    ASSERT_NEAR(s.t_s, static_cast<double>(k / static_cast<std::size_t>(w.robots)) * period, 1e-6);
    ASSERT_LE(std::fabs(s.p_W.x()), half);
    ASSERT_LE(std::fabs(s.p_W.y()), half);
    ASSERT_STRNE(s.mode, "");
  }
  int collected = 0;
  for (const TraceTag& g : t.tags) {
    if (std::isnan(g.collected_s)) continue;
    ++collected;
    EXPECT_GE(g.robot, 0);
    EXPECT_LE(g.collected_s, w.duration_s);
  }
  EXPECT_EQ(collected, r.collected);
  EXPECT_EQ(static_cast<long>(t.tags.size()), static_cast<long>(w.layout->resource_count()));
  const int pickups = Count(t, TraceEventKind::kPickup), deliveries = Count(t, TraceEventKind::kDelivery);
  // Every delivery was a pickup first; with carried resources, the collected are the
  // delivered (a robot may still carry one at the end).
  EXPECT_LE(deliveries, pickups);
  if (!read_collection) {
    EXPECT_EQ(deliveries, r.collected);
  }
  EXPECT_EQ(static_cast<double>(pickups), r.metric("pickups"));
  // Each pickup's neighbour count follows it (one may be under way at the end).
  const int counts = Count(t, TraceEventKind::kNeighbours);
  EXPECT_LE(counts, pickups);
  EXPECT_GE(counts, pickups - w.robots);
}

TEST(Trace, AGridTraceChangesNothingAndHoldsTheRun) {
  // Error of both kinds, so that misses, recorded finds and pheromones all occur.
  const WorldSpec w = Load("paper-grid.yaml", {"errors.positional_sigma_cells=2", "errors.detection_miss_rate=0.4"});
  const Genome g = Params(w, "paper-evolved.yaml");
  for (std::uint64_t rep = 0; rep < 3; ++rep) {
    const EvaluationSeeds seeds = SeedsForReplicate(7, rep);
    TraceLog trace;
    const EvaluationResult traced = EvaluateTraced(w, g, seeds, trace);
    ExpectSameResult(traced, Evaluate(w, g, seeds));
    ExpectWholeTrace(trace, w, traced, false);
    EXPECT_EQ(trace.world.engine, "grid");
    EXPECT_EQ(static_cast<double>(Count(trace, TraceEventKind::kMiss)), traced.metric("detection_misses"));
    EXPECT_EQ(static_cast<double>(Count(trace, TraceEventKind::kWaypointLaid)), traced.metric("pheromones_laid"));
    // The grid's neighbour counts are the result's.
    double counted = 0, present = 0;
    for (const TraceEvent& e : trace.events) {
      if (e.kind != TraceEventKind::kNeighbours) continue;
      counted += e.value, present += e.other;
      EXPECT_LE(e.value, e.other);  // a miss only loses neighbours
    }
    EXPECT_EQ(counted, traced.metric("neighbours_counted"));
    EXPECT_EQ(present, traced.metric("neighbours_true"));
    // Each delivery's recorded place is off its find by the positional error, and a
    // collected tag was delivered where it lay.
    int off = 0;
    for (const TraceEvent& e : trace.events) {
      if (e.kind != TraceEventKind::kDelivery) continue;
      off += (e.p_W - e.p_W_est).norm() > 1e-9;
      ASSERT_GE(e.tag, 0);
      EXPECT_EQ(trace.tags[static_cast<std::size_t>(e.tag)].p_W, e.p_W);
      EXPECT_EQ(trace.tags[static_cast<std::size_t>(e.tag)].collected_s, e.t_s);
    }
    EXPECT_GT(off, 0);
    // The CPFA declares its state: an informed search follows an informed trip's arrival.
    int informed = 0;
    for (const TraceSample& s : trace.samples) {
      ASSERT_TRUE(s.state == "informed" || s.state == "uninformed") << s.state;
      informed += s.state == "informed";
    }
    EXPECT_GT(informed, 0);
  }
}

TEST(Trace, AGridTraceFollowsTheRobotsStepByStep) {
  // A grid robot moves at most one cell a tick (a Kenneth move or a search step).
  const WorldSpec w = Load("iant-grid.yaml", {});
  const Genome g = Params(w, "example.yaml");
  TraceLog trace;
  const EvaluationResult r = EvaluateTraced(w, g, SeedsForReplicate(3, 0), trace);
  ExpectSameResult(r, Evaluate(w, g, SeedsForReplicate(3, 0)));
  ExpectWholeTrace(trace, w, r, false);
  const double cell = w.arena.cell_m();
  const std::size_t n = static_cast<std::size_t>(w.robots);
  for (std::size_t k = n; k < trace.samples.size(); ++k) {
    const Vec2 d = trace.samples[k].p_W - trace.samples[k - n].p_W;
    ASSERT_LE(std::max(std::fabs(d.x()), std::fabs(d.y())), cell * (1 + 1e-9)) << "sample " << k;
  }
}

TEST(Trace, APhysicsTraceChangesNothingAndHoldsTheRun) {
  // The iAnt world (camera, read collection) for two minutes, and the paper's physics
  // world (footprint detector, carried tags).
  struct Case {
    std::string world;
    std::vector<std::string> sets;
    bool read;
  };
  for (const Case& c : {Case{"iant.yaml", {"evaluation.duration_s=120"}, true},
                        Case{"paper-physics.yaml", {"evaluation.duration_s=240"}, false}}) {
    SCOPED_TRACE(c.world);
    const WorldSpec w = Load(c.world, c.sets);
    const Genome g = Params(w, "paper-evolved.yaml");
    const EvaluationSeeds seeds = SeedsForReplicate(1, 0);
    TraceLog trace;
    const EvaluationResult traced = EvaluateTraced(w, g, seeds, trace);
    ExpectSameResult(traced, Evaluate(w, g, seeds));
    ExpectWholeTrace(trace, w, traced, c.read);
    EXPECT_GT(traced.collected, 0);
    EXPECT_EQ(static_cast<double>(Count(trace, TraceEventKind::kRobotCollision)), traced.metric("robot_collisions"));
    EXPECT_EQ(static_cast<double>(Count(trace, TraceEventKind::kFenceCollision)), traced.metric("fence_collisions"));
    // The estimate is the robot's own: it drifts from the truth, and a nest fix resets it.
    double drift = 0;
    for (const TraceSample& s : trace.samples) drift = std::max(drift, (s.p_W - s.p_W_est).norm());
    EXPECT_GT(drift, 0.01);
    EXPECT_GT(Count(trace, TraceEventKind::kNestFix), 0);
  }
}

// gunzip of a whole file.
std::string Gunzip(const std::filesystem::path& p) {
  gzFile f = gzopen(p.c_str(), "rb");
  EXPECT_NE(f, nullptr) << p;
  if (!f) return {};
  std::string out;
  char buf[1 << 16];
  for (int n; (n = gzread(f, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  gzclose(f);
  return out;
}

TEST(Trace, TheFilesHoldEveryRowWithItsHeader) {
  const WorldSpec w = Load("paper-grid.yaml", {"errors.positional_sigma_cells=2"});
  const Genome g = Params(w, "paper-evolved.yaml");
  TraceLog trace;
  const EvaluationResult r = EvaluateTraced(w, g, SeedsForReplicate(1, 0), trace);
  const auto dir = Scratch("trace") / "replicate-0";
  app::WriteTrace(trace, dir.string(), {{"collected", r.collected}});
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "trace.json"));
  EXPECT_EQ(j["format"], "formica-trace");
  EXPECT_EQ(j["format_version"], app::kTraceFormatVersion);
  EXPECT_EQ(j["run"]["collected"], r.collected);
  EXPECT_EQ(j["world"]["robots"], w.robots);
  EXPECT_EQ(j["tags"]["collected"], r.collected);
  const std::vector<std::string> robots = testing::LinesOf(Gunzip(dir / "robots.csv.gz"));
  const std::vector<std::string> events = testing::LinesOf(Gunzip(dir / "events.csv.gz"));
  const std::vector<std::string> tags = testing::LinesOf(Slurp(dir / "tags.csv"));
  EXPECT_EQ(robots.size(), trace.samples.size() + 1);
  EXPECT_EQ(events.size(), trace.events.size() + 1);
  EXPECT_EQ(tags.size(), trace.tags.size() + 1);
  EXPECT_EQ(j["files"]["robots"]["rows"], trace.samples.size());
  EXPECT_EQ(j["files"]["events"]["rows"], trace.events.size());
  // Every row has the header's columns.
  auto columns = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  for (const auto* file : {&robots, &events, &tags}) {
    const auto want = columns(file->front());
    for (const std::string& line : *file) ASSERT_EQ(columns(line), want) << line;
  }
  EXPECT_EQ(robots.front(), "t_s,robot,x,y,yaw,x_est,y_est,yaw_est,mode,carrying,trip,target_x,target_y,state");
  // The last sample is at the evaluation's end.
  EXPECT_EQ(robots.back().substr(0, 5), "1800,");
}

TEST(TraceCli, ResultsAreTheSameWithOrWithoutATrace) {
  const auto dir = Scratch("trace");
  const std::string run = "evaluate --world " + kSrc + "/worlds/paper-grid.yaml --params " + kSrc +
                          "/worlds/params/paper-evolved.yaml --replicates 4 --seed 5 --set errors.detection_miss_rate=0.3";
  const testing::Outcome plain = RunFormica(run + " --out " + (dir / "plain").string() + " --format json", dir);
  ASSERT_EQ(plain.code, 0) << plain.err;
  const testing::Outcome traced = RunFormica(run + " --out " + (dir / "traced").string() + " --format json --trace " +
                                                 (dir / "tr").string() + " --trace-replicates 1,3",
                                             dir);
  ASSERT_EQ(traced.code, 0) << traced.err;
  EXPECT_EQ(Slurp(dir / "plain/evaluations.csv"), Slurp(dir / "traced/evaluations.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "tr/replicate-0"));
  EXPECT_FALSE(std::filesystem::exists(dir / "tr/replicate-2"));
  for (const char* k : {"1", "3"}) {
    const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "tr" / (std::string("replicate-") + k) / "trace.json"));
    EXPECT_EQ(j["run"]["replicate"], std::stoi(k));
    EXPECT_EQ(j["run"]["seed"], 5);
  }
  // The collected of replicate 3 in the trace is that row of evaluations.csv.
  const auto rows = testing::LinesOf(Slurp(dir / "plain/evaluations.csv"));
  const nlohmann::json j3 = nlohmann::json::parse(Slurp(dir / "tr/replicate-3/trace.json"));
  const std::string row = rows[4];
  std::vector<std::string> cells;
  for (std::size_t a = 0, b; a <= row.size(); a = b + 1) {
    b = std::min(row.find(',', a), row.size());
    cells.push_back(row.substr(a, b - a));
  }
  EXPECT_EQ(std::stoi(cells[4]), j3["run"]["collected"].get<int>());
}

TEST(TraceCli, BadTraceRequestsExitTwoNamingTheProblem) {
  const auto dir = Scratch("trace");
  const std::string run = "evaluate --world " + kSrc + "/worlds/paper-grid.yaml --params " + kSrc +
                          "/worlds/params/paper-evolved.yaml --replicates 3 --first-replicate 10";
  struct Case {
    std::string args, message;
  };
  testing::Write(dir, "a-file", "x");
  for (const Case& c : {
           Case{" --trace " + (dir / "t").string() + " --trace-replicates 3", "replicate 3 is not among those run (10-12)"},
           Case{" --trace " + (dir / "t").string() + " --trace-replicates 10,13", "replicate 13 is not among those run"},
           Case{" --trace " + (dir / "t").string() + " --trace-replicates 12-10", "runs backwards"},
           Case{" --trace " + (dir / "t").string() + " --trace-replicates x", "'x' is not a replicate index"},
           Case{" --trace " + (dir / "t").string() + " --trace-replicates 10,", "'' is not a replicate index"},
           Case{" --trace-replicates 10", "given without --trace"},
           Case{" --trace " + (dir / "a-file").string(), "a-file"},
       }) {
    SCOPED_TRACE(c.args);
    const testing::Outcome o = RunFormica(run + c.args, dir);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "t" / "trace.json"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "t"));
}

}  // namespace
}  // namespace formica
