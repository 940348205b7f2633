#pragma once
/// @file
/// Reads a trace folder that app/trace_writer.h wrote (docs/traces.md) back into columns,
/// checking it whole: trace.json of the format and version this formica writes, every file
/// it lists present, complete (a gzip stream that ends) and of the row count it states,
/// every row of the header's columns, samples at the sample period in robot order.
/// Anything else is a ConfigError naming the file and what is wrong (exit code 2).

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace formica::app {

/// A trace's samples, column by column (index k * robots + i: sample k of robot i).
struct TraceColumns {
  nlohmann::json header;  ///< trace.json
  int robots = 0;
  long samples = 0;  ///< per robot
  double sample_period_s = 0;
  std::vector<float> x, y, yaw, x_est, y_est, yaw_est, target_x, target_y;
  std::vector<std::uint8_t> mode, carrying, trip, state;  ///< indices into the name lists
  std::vector<std::string> modes, trips, states;
  struct Tag {
    double x = 0, y = 0, collected_s = -1;  ///< -1: never collected
    int robot = -1;
  };
  std::vector<Tag> tags;
  struct Event {
    double t_s = 0;
    int robot = -1;
    std::string kind;
    double x = NAN, y = NAN, x_est = NAN, y_est = NAN, value = NAN;
    int tag = -1, other = -1;
  };
  std::vector<Event> events;
};

/// Reads the trace folder `dir`.
TraceColumns ReadTraceFolder(const std::string& dir);

/// The contents of a gzip file, or a ConfigError naming it (absent, not gzip, truncated).
std::string ReadGzipFile(const std::string& path);

}  // namespace formica::app
