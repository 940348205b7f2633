#include "core/world_spec.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/diagnostics.h"
#include "core/engine.h"
#include "core/hash.h"
#include "core/plugin_loader.h"
#include "core/registry.h"
#include "core/schema.h"

namespace formica {


namespace {

// Reads `[x, y]` of finite numbers into out[0], out[1]; `non_negative`: each >= 0.
void ReadPair(const ConfigNode& n, bool non_negative, const char* why_negative, double out[2]) {
  if (!n.IsSequence() || n.Elements().size() != 2) n.Fail("must be a list of two numbers [x, y]");
  const std::vector<ConfigNode> e = n.Elements();
  for (int a = 0; a < 2; ++a) {
    const double v = e[static_cast<std::size_t>(a)].AsDouble();
    if (non_negative && v < 0) e[static_cast<std::size_t>(a)].Fail(std::string("must be >= 0 (got ") + FormatDouble(v) + "): " + why_negative);
    if (std::fabs(v) > 1e3) e[static_cast<std::size_t>(a)].Fail("must be within [-1000, 1000] (got " + FormatDouble(v) + ")");
    out[a] = v;
  }
}

const char* const kGridErrorModel =
    " is the grid's measured error model; the physics engine's errors emerge from its sensors (docs/iant-world.md)";

// The file's own keys: its name, the plug-in libraries it loads and its engine.
void DeclareFileKeys(Schema<WorldSpec>& s, const Registry* registry) {
  s.Custom({"name", KeyType::kString, "", {}, {}, "\"\"", {}, "a short name for the world"},
           [](const ConfigNode& n, WorldSpec&) { n.AsString(); });
  s.Custom({"description", KeyType::kString, "", {}, {}, "\"\"", {}, "free text"},
           [](const ConfigNode& n, WorldSpec&) { n.AsString(); });
  // Plug-in libraries: loaded before the world is read (formica does it; a program reading
  // worlds itself calls LoadPlugin, core/plugin_loader.h).
  s.Custom({"plugins", KeyType::kList, "", {}, {}, "[]", {},
            "plug-in libraries (paths relative to the world file) loaded before the world is read"},
           [registry](const ConfigNode& list, WorldSpec&) {
             if (!list.IsSequence()) list.Fail(kPluginsListExpected);
             Diagnostics problems;
             for (const ConfigNode& e : list.Elements()) {
               problems.Try([&] {
                 const std::string path = CanonicalPluginPath(ResolvePluginEntry(e.AsString(), list.file()));
                 if (registry->FindPlugin(path) == nullptr) {
                   e.Fail("plug-in " + path + " is not loaded (load a world's plugins: before reading it: LoadPlugin, "
                          "core/plugin_loader.h)");
                 }
               });
             }
             problems.ThrowIfAny();
           });
  s.Joined({"engine", KeyType::kString, "", {}, {}, "", {},
            "engine id: grid or physics (whose own keys are listed under it)"})
      .Required();
}

// The arena and the nest.
void DeclareArenaKeys(Schema<WorldSpec>& s) {
  s.Integer("arena.cells", [](WorldSpec& w) -> int& { return w.arena.cells; }, "cells", 3, 10000,
            "lattice cells per side")
      .Then([](WorldSpec& w) { w.arena.nest = Cell{w.arena.cells / 2, w.arena.cells / 2}; });
  s.Number("arena.size_m", [](WorldSpec& w) -> double& { return w.arena.size_m; }, "m",
           Interval::Closed(kMinArenaM, kMaxArenaM), "side length of the square arena; one cell is size_m / cells");
  s.Custom({"nest.cell", KeyType::kPair, "cells", {}, {}, "[cells/2, cells/2]", {},
            "the nest cell, on the lattice 0..cells-1"},
           [](const ConfigNode& n, WorldSpec& w) {
             const std::vector<ConfigNode> e = n.Elements();
             if (e.size() != 2) n.Fail("expected [x, y], got a list of " + std::to_string(e.size()));
             w.arena.nest = Cell{static_cast<int>(e[0].AsInt()), static_cast<int>(e[1].AsInt())};
           });
}

// The team: its size, its controller and the controller's settings, and the layout it forages.
void DeclareTeamKeys(Schema<WorldSpec>& s, const Registry* registry) {
  auto or_declared = [](const std::string& id) { return id.empty() ? std::string("required (no default declared)") : id; };
  const std::string controller = registry ? or_declared(registry->default_controller()) : "the registry's default";
  const std::string layout = registry ? or_declared(registry->default_layout()) : "the registry's default";
  s.Integer("robots.count", &WorldSpec::robots, "", 1, 100000, "robots in the team");
  s.Custom({"robots.controller", KeyType::kString, "", {}, {}, controller, {}, "controller plug-in id"},
           [registry](const ConfigNode& n, WorldSpec& w) {
             w.controller_id = n.AsString();
             w.controller = registry->FindController(w.controller_id);
             if (!w.controller) {
               n.Fail("unknown controller '" + w.controller_id + "' (known: " + registry->ControllerIds() + ")");
             }
           });
  s.Joined({"robots.settings", KeyType::kMapping, "", {}, {}, "{}", {},
            "the controller's fixed settings (its own keys, listed under it by `formica plugins`)"});
  s.Joined({"layout.type", KeyType::kString, "", {}, {}, layout, {},
            "layout plug-in id; the layout's own keys (listed under it) sit beside it"});
  s.OpenSection("layout");
}

// The evaluation's length, in the study's ticks or in seconds.
void DeclareLengthKeys(Schema<WorldSpec>& s) {
  s.Custom({"evaluation.ticks", KeyType::kInteger, "ticks", Interval::Closed(1, std::llround(SecondsToTicks(kMaxDurationS))),
            {}, "6750", {}, "evaluation length in ticks of 1800/6750 s"},
           [](const ConfigNode& t, WorldSpec& w) {
             const long long v = t.AsInt();
             const long long max_ticks = std::llround(SecondsToTicks(kMaxDurationS));
             if (v < 1 || v > max_ticks) {
               t.Fail("must be in [1, " + std::to_string(max_ticks) + "] ticks (at most " + FormatDouble(kMaxDurationS) +
                      " s; got " + std::to_string(v) + ")");
             }
             w.duration_s = TicksToSeconds(static_cast<double>(v));
             w.duration_location = t.Location();
             w.duration_key = "evaluation.ticks";
           });
  s.Custom({"evaluation.duration_s", KeyType::kNumber, "s", Interval::OpenClosed(0, kMaxDurationS), {}, "1800", {},
            "evaluation length (instead of ticks)"},
           [](const ConfigNode& d, WorldSpec& w) {
             const double v = d.AsDouble();
             if (!(v > 0 && v <= kMaxDurationS)) {
               d.Fail("must be > 0 and <= " + FormatDouble(kMaxDurationS) + " s (got " + FormatDouble(v) + ")");
             }
             w.duration_s = v;
             w.duration_location = d.Location();
             w.duration_key = "evaluation.duration_s";
           })
      .Either("evaluation.ticks", "set either evaluation.ticks or evaluation.duration_s, not both");
}

// The injected error models (docs/model.md, section 3).
void DeclareErrorKeys(Schema<WorldSpec>& s) {
  s.Custom({"errors.positional_sigma_cells", KeyType::kNumber, "cells", Interval::Closed(0, kMaxSigmaCells), {}, "0", {},
            "positional error: Gaussian sigma per axis, in cells"},
           [](const ConfigNode& n, WorldSpec& w) {
             const double v = n.AsDouble();
             if (v < 0) n.Fail("must be >= 0 (got " + FormatDouble(v) + ")");
             if (v > kMaxSigmaCells) n.Fail("must be at most " + FormatDouble(kMaxSigmaCells) + " cells (got " + FormatDouble(v) + ")");
             w.errors.positional_sigma_cells = v;
             w.errors.sigma_reading = ErrorSpec::SigmaReading::kCells;
           });
  s.Custom({"errors.positional_sigma_m", KeyType::kNumber, "m", Interval::AtLeast(0), {}, "0", {},
            "positional error sigma in metres (converted with the cell size; at most 10000 cells); not with _cells"},
           [](const ConfigNode& n, WorldSpec& w) {
             const double v = n.AsDouble();
             if (v < 0) n.Fail("must be >= 0 (got " + FormatDouble(v) + ")");
             if (!(v / w.arena.cell_m() <= kMaxSigmaCells)) {
               n.Fail(FormatDouble(v) + " m is " + FormatDouble(v / w.arena.cell_m()) + " cells of " +
                      FormatDouble(w.arena.cell_m()) + " m; at most " + FormatDouble(kMaxSigmaCells) + " cells");
             }
             w.errors.positional_sigma_cells = v / w.arena.cell_m();
             w.errors.sigma_reading = ErrorSpec::SigmaReading::kMetres;
           })
      .Either("errors.positional_sigma_cells",
              "set exactly one of errors.positional_sigma_cells and errors.positional_sigma_m, not both");
  s.Custom({"errors.detection_miss_rate", KeyType::kNumber, "probability", Interval::ClosedOpen(0, 1), {}, "0", {},
            "chance to miss a resource, per search step and per neighbour (unless errors.neighbour_miss_rate)"},
           [](const ConfigNode& n, WorldSpec& w) {
             const double v = n.AsDouble();
             if (v < 0 || v >= 1) n.Fail("must be in [0, 1) (got " + FormatDouble(v) + ")");
             w.errors.detection_miss_rate = v;
           });
  s.Custom({"errors.neighbour_miss_rate", KeyType::kNumber, "probability", Interval::ClosedOpen(0, 1), {},
            "errors.detection_miss_rate", {}, "chance to miss each neighbour in a count"},
           [](const ConfigNode& n, WorldSpec& w) {
             const double v = n.AsDouble();
             if (v < 0 || v >= 1) n.Fail("must be in [0, 1) (got " + FormatDouble(v) + ")");
             w.errors.neighbour_miss_rate = v;
             w.errors.neighbour_miss_given = true;
           })
      .Only("grid", std::string("errors.neighbour_miss_rate") + kGridErrorModel);
  // Each robot's constant bias (grid only): what a return to one's own find undoes.
  s.Number("errors.robot_bias.scale_sd", [](WorldSpec& w) -> double& { return w.errors.robot_bias.scale_sd; }, "",
           Interval::Closed(0, 0.5),
           "sd of the log of each robot's odometry scale, drawn once per evaluation: a find is recorded at the nest "
           "plus its offset times the scale, and a trip ends where the robot's own scaled offset reaches its target")
      .Only("grid", std::string("errors.robot_bias.scale_sd") + kGridErrorModel);
  s.Number("errors.robot_bias.heading_sd_deg", [](WorldSpec& w) -> double& { return w.errors.robot_bias.heading_sd_rad; },
           "deg", Interval::Closed(0, 45),
           "sd of each robot's constant heading offset, drawn once per evaluation: the offset from the nest turned by "
           "it on recording, and back on the way out",
           std::numbers::pi / 180.0)
      .Only("grid", std::string("errors.robot_bias.heading_sd_deg") + kGridErrorModel);
  // The lab's measured model (grid only): errors.localisation and errors.travel, each
  // {slope: [x, y], intercept_m: [x, y]}, both given.
  for (const auto& [model, what] : {std::pair{"localisation", "where a find is recorded, sd per axis max(slope d + "
                                                             "intercept_m, 0) m, d its distance from the nest"},
                                    std::pair{"travel", "where a trip to a remembered place ends, sd per axis as "
                                                        "errors.localisation, d the target's distance"}}) {
    const std::string key = std::string("errors.") + model;
    DistanceError ErrorSpec::*field = std::string(model) == "localisation" ? &ErrorSpec::localisation : &ErrorSpec::travel;
    s.Custom({key + ".slope", KeyType::kPair, "m/m", Interval::Closed(0, 1e3), {}, "[0, 0]", {},
              std::string("the lab's measured model: ") + what + "; not with a sigma above 0", true},
             [field](const ConfigNode& n, WorldSpec& w) {
               ReadPair(n, true, "an error that shrinks with distance from the nest is not a model of drift",
                        (w.errors.*field).slope);
               (w.errors.*field).on = true;
             })
        .Only("grid", key + kGridErrorModel)
        .Fallback("off");
    s.Custom({key + ".intercept_m", KeyType::kPair, "m", Interval::Closed(-1e3, 1e3), {}, "[0, 0]", {},
              "the " + std::string(model) + " model's intercepts (negative: no error below the root)", true},
             [field](const ConfigNode& n, WorldSpec& w) { ReadPair(n, false, "", (w.errors.*field).intercept_m); })
        .Only("grid", key + kGridErrorModel)
        .Fallback("off");
  }
}

}  // namespace

Schema<WorldSpec> WorldKeySchema(const Registry* registry) {
  Schema<WorldSpec> s;
  DeclareFileKeys(s, registry);
  DeclareArenaKeys(s);
  DeclareTeamKeys(s, registry);
  DeclareLengthKeys(s);
  DeclareErrorKeys(s);
  return s;
}

std::vector<KeyDoc> WorldKeys(const Registry* registry) { return WorldKeySchema(registry).Docs(); }

namespace {

// The nest cell on the lattice (nest.cell against arena.cells), blamed on the one a --set gave.
void CheckNest(const ConfigNode& root, const WorldSpec& w, Diagnostics& problems) {
  const std::optional<ConfigNode> c = Schema<WorldSpec>::At(root, "nest.cell");
  if (!c || w.arena.InGrid(w.arena.nest)) return;
  const std::string got = "[" + std::to_string(w.arena.nest.x) + ", " + std::to_string(w.arena.nest.y) + "]";
  const std::optional<ConfigNode> cells = Schema<WorldSpec>::At(root, "arena.cells");
  if (cells && &Blame(*c, *cells) == &*cells) {
    problems.Add(ConfigError(cells->Location(), "arena.cells",
                             std::to_string(w.arena.cells) + " cells leave the nest cell " + got + " (" + c->Location() +
                                 ") off the lattice 0.." + std::to_string(w.arena.cells - 1)));
    return;
  }
  problems.Add(c->Error("must lie on the arena's lattice 0.." + std::to_string(w.arena.cells - 1) + " (got " + got + ")"));
}

// The controller (the registry's default where the world names none) and its fixed settings.
void ReadController(const ConfigNode& root, const Registry& registry, WorldSpec& w, Diagnostics& problems) {
  if (!w.controller && !Schema<WorldSpec>::At(root, "robots.controller")) {
    problems.Try([&] {
      if (w.controller_id.empty()) root.Fail("robots.controller: missing, and no default controller is declared");
      w.controller = registry.FindController(w.controller_id);
      if (!w.controller) root.Fail("robots.controller: the default controller '" + w.controller_id + "' is not registered");
    });
  }
  problems.Try([&] {
    if (!w.controller) return;
    const std::optional<ConfigNode> robots = root.Find("robots");
    std::optional<ConfigNode> node;
    if (robots && robots->IsMap()) node = robots->Find("settings");
    w.settings = ReadSettings(node ? &*node : nullptr, w.controller->settings(), w.controller_id,
                              robots ? robots->Location() : root.file());
  });
}

// The layout plug-in (layout.type, else the registry's default) configured from its section.
void ReadLayout(const ConfigNode& root, const Registry& registry, WorldSpec& w, Diagnostics& problems) {
  w.layout_id = registry.default_layout();
  problems.Try([&] {
    auto layout = root.Find("layout");
    ConfigNode node = layout ? *layout : ConfigNode::LoadString("{}", root.file());
    if (layout) {
      layout->RequireMap();
      if (auto t = layout->Find("type")) w.layout_id = t->AsString();
    }
    if (w.layout_id.empty()) (layout ? *layout : root).Fail("layout.type: missing, and no default layout is declared");
    const LayoutPlugin* plugin = registry.FindLayout(w.layout_id);
    if (!plugin) {
      (layout && layout->Has("type") ? layout->Child("type") : root)
          .Fail("unknown layout '" + w.layout_id + "' (known: " + registry.LayoutIds() + ")");
    }
    w.layout = plugin->Configure(node);
  });
}

// The measured model replaces the sigma: both at once would perturb twice.
void CheckSigmaAgainstModel(const ConfigNode& root, const WorldSpec& w, Diagnostics& problems) {
  if (!w.errors.localisation.on && !w.errors.travel.on) return;
  if (w.errors.positional_sigma_cells <= 0) return;
  for (const char* key : {"errors.positional_sigma_cells", "errors.positional_sigma_m"}) {
    if (auto n = Schema<WorldSpec>::At(root, key)) {
      problems.Add(n->Error("a positional sigma above 0 cannot be combined with errors.localisation or errors.travel "
                            "(the measured model replaces it); set it to 0 or remove the models"));
      return;
    }
  }
}

}  // namespace

WorldSpec ReadWorldSpec(const ConfigNode& root, const Registry& registry) {
  WorldSpec w;
  w.file = root.file();
  w.duration_location = root.file();
  Diagnostics problems;
  root.RequireMap();
  // The engine first: it names the extra sections the file may hold.
  problems.Try([&] {
    if (auto n = root.Find("engine")) {
      w.engine_id = n->AsString();
      w.engine = registry.FindEngine(w.engine_id);
      if (!w.engine) n->Fail("unknown engine '" + w.engine_id + "' (known: " + registry.EngineIds() + ")");
    }
  });
  w.controller_id = registry.default_controller();
  // (An unknown engine, already refused, judges no key's engine.)
  WorldKeySchema(&registry).Read(root, w, problems, w.engine ? w.engine_id : "",
                                 w.engine ? w.engine->WorldSections() : std::vector<std::string>{});
  // The rules that join keys, or keys and the registry.
  CheckNest(root, w, problems);
  ReadController(root, registry, w, problems);
  ReadLayout(root, registry, w, problems);
  CheckSigmaAgainstModel(root, w, problems);
  problems.ThrowIfAny();
  w.controller_origin = registry.Origin(w.controller);
  // The layout must fit the arena (so that drawing one never fails in a run).
  if (const std::string why = w.layout->Misfit(w.arena); !why.empty()) {
    auto layout = root.Find("layout");
    auto arena = root.Find("arena");
    const std::optional<ConfigNode> cells = arena && arena->Has("cells") ? arena->Find("cells") : std::nullopt;
    const ConfigNode at = layout ? (cells ? Blame(*layout, *cells) : *layout) : cells ? *cells : root;
    problems.Add(ConfigError(at.Location(), at.path() == "arena.cells" ? "arena.cells" : "layout", why));
  }
  if (w.engine) {
    for (const ConfigError& e : w.engine->Validate(w)) problems.Add(e);
  }
  problems.ThrowIfAny();
  problems.Try([&] { w.engine_data = w.engine->Prepare(w, root); });
  problems.ThrowIfAny();
  return w;
}

Layout DrawLayout(const WorldSpec& world, Rng& rng) {
  Layout layout = world.layout->Generate(world.arena, rng);
  const ArenaGeometry& a = world.arena;
  auto fault = [&](const std::string& what) {
    return std::runtime_error("layout '" + world.layout_id + "' returned " + what + " (" + std::to_string(a.cells) + "x" +
                              std::to_string(a.cells) + " lattice, " + std::to_string(world.layout->resource_count()) +
                              " resources declared)");
  };
  std::vector<char> taken(static_cast<std::size_t>(a.cells) * static_cast<std::size_t>(a.cells), 0);
  for (const Cell& c : layout.resources) {
    if (!a.InGrid(c)) throw fault("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ") off the lattice");
    char& t = taken[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(a.cells) + static_cast<std::size_t>(c.x)];
    if (t) throw fault("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ") twice");
    t = 1;
  }
  if (static_cast<long>(layout.resources.size()) != static_cast<long>(world.layout->resource_count())) {
    throw fault(std::to_string(layout.resources.size()) + " cells");
  }
  return layout;
}

WorldSpec LoadWorldFile(const std::string& path, const std::vector<ConfigOverride>& overrides,
                        const Registry& registry) {
  for (const ConfigOverride& o : overrides) {
    if (o.path == "plugins" || o.path.rfind("plugins.", 0) == 0) {
      throw ConfigError("--set " + o.path + "=" + o.value, "plugins",
                        "plug-ins cannot be set with --set (they load before the world is read): use --plugin PATH");
    }
  }
  const ConfigNode root = ConfigNode::LoadFile(path, overrides);
  WorldSpec w = ReadWorldSpec(root, registry);
  // Identify the input: the file's bytes and the overrides.
  std::uint64_t h = Fnv1a(ReadInputFile(path));
  for (const ConfigOverride& o : overrides) h = Fnv1a(o.path + "=" + o.value + "\n", h);
  w.hash = h;
  w.overrides = overrides;
  return w;
}

}  // namespace formica
