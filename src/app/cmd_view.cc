// `formica view TRACE --out run.html`: one self-contained page that plays a trace
// (docs/traces.md) in a browser, from a file, with no server and no network: three.js
// (Debian's libjs-three) and the trace inlined.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/output.h"
#include "app/trace_reader.h"
#include "app/viewer_page.h"
#include "core/error.h"
#include "core/io.h"

namespace formica::app {

void AddViewOptions(CLI::App& app, ViewOptions& o) {
  app.add_option("trace", o.trace, "a trace folder (formica evaluate --trace DIR writes DIR/replicate-K)")->required();
  app.add_option("--out", o.out, "the page to write (default: TRACE/view.html)");
}

std::string Base64(const void* data, std::size_t n) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
  }
  if (i + 1 == n) {
    const unsigned v = p[i] << 16;
    out += k[v >> 18], out += k[(v >> 12) & 63], out += "==";
  } else if (i + 2 == n) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8);
    out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += '=';
  }
  return out;
}

namespace {

template <typename T>
std::string Column(const std::vector<T>& v) {
  return Base64(v.data(), v.size() * sizeof(T));
}

// Text for an HTML element's content.
std::string HtmlText(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// The page's data: the trace's columns and what the page draws of its events.
nlohmann::json PageData(const TraceColumns& t, const std::string& title) {
  const nlohmann::json& w = t.header.at("world");
  nlohmann::json d;
  d["title"] = title;
  d["robots"] = t.robots;
  d["samples"] = t.samples;
  d["sample_period_s"] = t.sample_period_s;
  d["arena_m"] = w.at("arena_m");
  d["cells"] = w.at("cells");
  d["nest"] = w.at("nest");
  d["x"] = Column(t.x), d["y"] = Column(t.y), d["yaw"] = Column(t.yaw);
  d["x_est"] = Column(t.x_est), d["y_est"] = Column(t.y_est), d["yaw_est"] = Column(t.yaw_est);
  d["mode"] = Column(t.mode), d["carrying"] = Column(t.carrying), d["trip"] = Column(t.trip), d["state"] = Column(t.state);
  d["modes"] = t.modes, d["trips"] = t.trips, d["states"] = t.states;
  nlohmann::json tags = nlohmann::json::array();
  for (const TraceColumns::Tag& g : t.tags) tags.push_back({g.x, g.y, g.collected_s});
  d["tags"] = tags;
  // Waypoints: each laid one with the time it is gone (-1: never), matched by place.
  nlohmann::json wps = nlohmann::json::array();
  std::multimap<std::pair<double, double>, std::size_t> open;
  for (const TraceColumns::Event& e : t.events) {
    if (e.kind == "waypoint_laid") {
      open.emplace(std::pair{e.x, e.y}, wps.size());
      wps.push_back({e.x, e.y, e.t_s, -1.0});
    } else if (e.kind == "waypoint_gone") {
      const auto it = open.find(std::pair{e.x, e.y});
      if (it == open.end()) continue;
      wps[it->second][3] = e.t_s;
      open.erase(it);
    }
  }
  d["waypoints"] = wps;
  return d;
}

// `json` safe inside a <script> element: no "<" (so no "</script>") outside its strings,
// and none inside them either.
std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (const char c : json) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

}  // namespace

int RunView(const ViewOptions& o) {
  const std::string out = o.out.empty() ? o.trace + "/view.html" : o.out;
  const TraceColumns t = ReadTraceFolder(o.trace);
  const std::string three_path = FORMICA_THREE_JS;
  if (!std::filesystem::is_regular_file(three_path)) {
    throw ConfigError(three_path, "", "missing: the viewer draws with three.js from Debian's libjs-three (scripts/setup installs it)");
  }
  PrepareOut(out, OutKind::kFile, "view");
  const std::string three = ReadFile(three_path);
  const nlohmann::json& run = t.header.value("run", nlohmann::json::object());
  std::string title = "formica trace";
  if (run.contains("world_file")) title += ": " + run["world_file"].get<std::string>();
  if (run.contains("params_file")) title += ", " + run["params_file"].get<std::string>();
  if (run.contains("replicate")) title += ", replicate " + run["replicate"].dump();
  if (run.contains("seed")) title += " (seed " + run["seed"].dump() + ")";

  // The template's three places, filled in one pass (nothing inserted is read again).
  const std::string page = ViewerPage();
  const std::vector<std::pair<std::string, std::string>> fill = {
      {"@FORMICA_TITLE@", HtmlText(title)},
      {"@FORMICA_THREE@", three},
      {"@FORMICA_TRACE@", ScriptSafe(PageData(t, title).dump())}};
  std::string html;
  html.reserve(page.size() + three.size() + 16 * static_cast<std::size_t>(t.samples * t.robots));
  std::size_t at = 0;
  for (;;) {
    std::size_t best = std::string::npos;
    const std::pair<std::string, std::string>* which = nullptr;
    for (const auto& f : fill) {
      const std::size_t p = page.find(f.first, at);
      if (p < best) best = p, which = &f;
    }
    if (which == nullptr) break;
    html.append(page, at, best - at);
    html += which->second;
    at = best + which->first.size();
  }
  html.append(page, at, std::string::npos);
  WriteFileAtomic(out, html);
  Out() << "formica view: " << out << " (" << t.robots << " robots, " << t.samples << " samples, "
            << t.events.size() << " events; open it in a browser)\n";
  return 0;
}

}  // namespace formica::app
