#include "app/trace_reader.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "app/trace_writer.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/io.h"

namespace formica::app {

std::string ReadGzipFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ConfigError(path, "", "missing (not a file)");
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) throw ConfigError(path, "", "cannot be opened");
  std::string out;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  int err = Z_OK;
  const std::string what = n < 0 ? gzerror(f, &err) : "";
  // A stream cut short reads to its end without error; gzclose_r then says so.
  const int closed = gzclose_r(f);
  if (n < 0) throw ConfigError(path, "", "not a whole gzip file (" + what + ")");
  if (closed == Z_BUF_ERROR) throw ConfigError(path, "", "truncated: its gzip stream ends early");
  if (closed != Z_OK) throw ConfigError(path, "", "not a whole gzip file");
  return out;
}

namespace {

// A table: its header line must be `want`, every row of its width, `rows` rows.
class Table {
 public:
  Table(std::string file, const std::string& text, const std::string& want, long rows) : file_(std::move(file)) {
    std::size_t at = 0;
    long line = 0;
    while (at < text.size()) {
      const std::size_t end = std::min(text.find('\n', at), text.size());
      ++line;
      if (line == 1) {
        if (text.compare(at, end - at, want) != 0) {
          throw ConfigError(file_ + ":1", "", "not a formica trace table: its header is not '" + want + "'");
        }
      } else {
        rows_.push_back(CsvSplit(text.substr(at, end - at)));
        if (rows_.back().size() != CsvSplit(want).size()) {
          throw ConfigError(file_ + ":" + std::to_string(line), "",
                            std::to_string(rows_.back().size()) + " cells where the header has " +
                                std::to_string(CsvSplit(want).size()));
        }
      }
      at = end + 1;
    }
    if (line == 0) throw ConfigError(file_, "", "empty: not a formica trace table");
    if (static_cast<long>(rows_.size()) != rows) {
      throw ConfigError(file_, "", std::to_string(rows_.size()) + " rows where trace.json says " + std::to_string(rows) +
                                       " (cut short, or not this trace's)");
    }
  }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  double Number(std::size_t row, std::size_t col, bool empty_ok = false) const {
    const std::string& s = rows_[row][col];
    if (s.empty() && empty_ok) return NAN;
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
      throw ConfigError(file_ + ":" + std::to_string(row + 2), "", "'" + s + "' is not a number");
    }
    return v;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::vector<std::string>> rows_;
};

// The index of `name` in `names`, added if new (at most 256 names).
std::uint8_t IndexOf(std::vector<std::string>& names, const std::string& name, const std::string& where) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return static_cast<std::uint8_t>(k);
  }
  if (names.size() >= 256) throw ConfigError(where, "", "more than 256 distinct values in one column");
  names.push_back(name);
  return static_cast<std::uint8_t>(names.size() - 1);
}

}  // namespace

TraceColumns ReadTraceFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw ConfigError(dir, "", "not a trace folder (no such folder)");
  const std::string json_path = dir + "/trace.json";
  if (!fs::is_regular_file(json_path)) {
    throw ConfigError(dir, "", "not a trace folder: no trace.json (not written by formica evaluate --trace, or cut short)");
  }
  TraceColumns t;
  try {
    t.header = nlohmann::json::parse(ReadFile(json_path));
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(json_path, "", std::string("not JSON: ") + e.what());
  }
  const nlohmann::json& h = t.header;
  if (!h.is_object() || h.value("format", "") != "formica-trace") {
    throw ConfigError(json_path, "format", "not a formica trace (its format is not formica-trace)");
  }
  if (h.value("format_version", 0) != kTraceFormatVersion) {
    throw ConfigError(json_path, "format_version",
                      "version " + h.value("format_version", nlohmann::json(nullptr)).dump() + ", this formica reads " +
                          std::to_string(kTraceFormatVersion));
  }
  long robot_rows = 0, event_rows = 0, tag_rows = 0;
  try {
    t.robots = h.at("world").at("robots").get<int>();
    t.sample_period_s = h.at("world").at("sample_period_s").get<double>();
    robot_rows = h.at("files").at("robots").at("rows").get<long>();
    event_rows = h.at("files").at("events").at("rows").get<long>();
    tag_rows = h.at("files").at("tags").at("rows").get<long>();
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(json_path, "", std::string("incomplete: ") + e.what());
  }
  if (t.robots <= 0 || !(t.sample_period_s > 0) || robot_rows % t.robots != 0) {
    throw ConfigError(json_path, "world", "robots, sample period and row count do not agree");
  }
  t.samples = robot_rows / t.robots;

  const std::string robots_path = dir + "/robots.csv.gz";
  const Table r(robots_path, ReadGzipFile(robots_path),
                "t_s,robot,x,y,yaw,x_est,y_est,yaw_est,mode,carrying,trip,target_x,target_y,state", robot_rows);
  const std::size_t n = r.rows().size();
  for (auto* v : {&t.x, &t.y, &t.yaw, &t.x_est, &t.y_est, &t.yaw_est, &t.target_x, &t.target_y}) v->resize(n);
  for (auto* v : {&t.mode, &t.carrying, &t.trip, &t.state}) v->resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const long sample = static_cast<long>(k) / t.robots;
    const int robot = static_cast<int>(k % static_cast<std::size_t>(t.robots));
    const double at = r.Number(k, 0);
    if (std::fabs(at - static_cast<double>(sample) * t.sample_period_s) > 1e-6 * std::max(1.0, at) ||
        r.Number(k, 1) != robot) {
      throw ConfigError(robots_path + ":" + std::to_string(k + 2), "",
                        "not sample " + std::to_string(sample) + " of robot " + std::to_string(robot) +
                            " (samples come every sample period, robot by robot)");
    }
    t.x[k] = static_cast<float>(r.Number(k, 2));
    t.y[k] = static_cast<float>(r.Number(k, 3));
    t.yaw[k] = static_cast<float>(r.Number(k, 4));
    t.x_est[k] = static_cast<float>(r.Number(k, 5));
    t.y_est[k] = static_cast<float>(r.Number(k, 6));
    t.yaw_est[k] = static_cast<float>(r.Number(k, 7));
    const std::string where = robots_path + ":" + std::to_string(k + 2);
    t.mode[k] = IndexOf(t.modes, r.rows()[k][8], where);
    t.carrying[k] = r.rows()[k][9] == "1" ? 1 : 0;
    t.trip[k] = IndexOf(t.trips, r.rows()[k][10], where);
    t.target_x[k] = static_cast<float>(r.Number(k, 11));
    t.target_y[k] = static_cast<float>(r.Number(k, 12));
    t.state[k] = IndexOf(t.states, r.rows()[k][13], where);
  }

  const std::string events_path = dir + "/events.csv.gz";
  const Table e(events_path, ReadGzipFile(events_path), "t_s,robot,event,x,y,x_est,y_est,tag,value,other", event_rows);
  for (std::size_t k = 0; k < e.rows().size(); ++k) {
    TraceColumns::Event ev;
    ev.t_s = e.Number(k, 0);
    ev.robot = static_cast<int>(e.Number(k, 1));
    ev.kind = e.rows()[k][2];
    ev.x = e.Number(k, 3, true);
    ev.y = e.Number(k, 4, true);
    ev.x_est = e.Number(k, 5, true);
    ev.y_est = e.Number(k, 6, true);
    const double tag = e.Number(k, 7, true), other = e.Number(k, 9, true);
    ev.tag = std::isnan(tag) ? -1 : static_cast<int>(tag);
    ev.value = e.Number(k, 8, true);
    ev.other = std::isnan(other) ? -1 : static_cast<int>(other);
    t.events.push_back(std::move(ev));
  }

  const std::string tags_path = dir + "/tags.csv";
  if (!fs::is_regular_file(tags_path)) throw ConfigError(tags_path, "", "missing (not a file)");
  const Table g(tags_path, ReadFile(tags_path), "tag,x,y,collected_s,robot", tag_rows);
  for (std::size_t k = 0; k < g.rows().size(); ++k) {
    TraceColumns::Tag tag;
    tag.x = g.Number(k, 1);
    tag.y = g.Number(k, 2);
    const double c = g.Number(k, 3, true), who = g.Number(k, 4, true);
    tag.collected_s = std::isnan(c) ? -1 : c;
    tag.robot = std::isnan(who) ? -1 : static_cast<int>(who);
    t.tags.push_back(tag);
  }
  return t;
}

}  // namespace formica::app
