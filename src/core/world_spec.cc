#include "core/world_spec.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/diagnostics.h"
#include "core/engine.h"
#include "core/hash.h"
#include "core/plugin_loader.h"
#include "core/registry.h"

namespace formica {

namespace {

// Reads a `[x, y]` cell.
Cell ReadCell(const ConfigNode& n) {
  const std::vector<ConfigNode> e = n.Elements();
  if (e.size() != 2) n.Fail("expected [x, y], got a list of " + std::to_string(e.size()));
  return Cell{static_cast<int>(e[0].AsInt()), static_cast<int>(e[1].AsInt())};
}

}  // namespace

std::vector<KeyDoc> WorldKeys(const Registry* registry) {
  auto or_declared = [](const std::string& id) { return id.empty() ? std::string("required (no default declared)") : id; };
  const std::string controller = registry ? or_declared(registry->default_controller()) : "the registry's default";
  const std::string layout = registry ? or_declared(registry->default_layout()) : "the registry's default";
  return {
      {"name", "string", "", "\"\"", "a short name for the world"},
      {"description", "string", "", "\"\"", "free text"},
      {"plugins", "list", "", "[]",
       "plug-in libraries (paths relative to the world file) loaded before the world is read"},
      {"engine", "string", "", "required", "engine id: grid or physics (whose own keys are listed under it)"},
      {"arena.cells", "integer", "cells", "90", "lattice cells per side"},
      {"arena.size_m", "number", "m", "10.0", "side length of the square arena"},
      {"nest.cell", "[x, y]", "cells", "[45, 45]", "the nest cell"},
      {"robots.count", "integer", "", "6", "robots in the team"},
      {"robots.controller", "string", "", controller, "controller plug-in id"},
      {"robots.settings", "mapping", "", "{}",
       "the controller's fixed settings (its own keys, listed under it by `formica plugins`)"},
      {"layout.type", "string", "", layout, "layout plug-in id (see its keys)"},
      {"evaluation.ticks", "integer", "ticks", "6750", "evaluation length in ticks of 1800/6750 s"},
      {"evaluation.duration_s", "number", "s", "1800", "evaluation length (instead of ticks)"},
      {"errors.positional_sigma_cells", "number", "cells", "0",
       "positional error: Gaussian sigma per axis, in cells"},
      {"errors.positional_sigma_m", "number", "m", "0",
       "positional error sigma in metres (converted with the cell size); not with _cells"},
      {"errors.detection_miss_rate", "number", "probability", "0",
       "chance to miss a resource, per search step and per neighbour (unless errors.neighbour_miss_rate), in [0, 1)"},
      {"errors.neighbour_miss_rate", "number", "probability", "errors.detection_miss_rate",
       "chance to miss each neighbour in a count, in [0, 1) (grid)"},
      {"errors.localisation.slope", "[x, y]", "m/m", "[0, 0]",
       "measured model: where a find is recorded, sd per axis max(slope d + intercept_m, 0), d its distance from the nest (grid; not with a sigma)"},
      {"errors.localisation.intercept_m", "[x, y]", "m", "[0, 0]", "the localisation model's intercepts"},
      {"errors.travel.slope", "[x, y]", "m/m", "[0, 0]",
       "measured model: where a trip to a remembered place ends, sd per axis as errors.localisation, d the target's distance (grid; not with a sigma)"},
      {"errors.travel.intercept_m", "[x, y]", "m", "[0, 0]", "the travel model's intercepts"},
  };
}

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

// Reads errors.localisation or errors.travel: {slope: [x, y], intercept_m: [x, y]}.
void ReadDistanceError(const ConfigNode& m, DistanceError& out, Diagnostics& problems) {
  m.RequireMap();
  m.ExpectKeys({"slope", "intercept_m"});
  problems.Try([&] {
    ReadPair(m.Child("slope"), true, "an error that shrinks with distance from the nest is not a model of drift", out.slope);
  });
  problems.Try([&] { ReadPair(m.Child("intercept_m"), false, "", out.intercept_m); });
  out.on = true;
}

}  // namespace

WorldSpec ReadWorldSpec(const ConfigNode& root, const Registry& registry) {
  WorldSpec w;
  w.file = root.file();
  w.duration_location = root.file();
  Diagnostics problems;
  root.RequireMap();
  // Engine (first: it names the extra sections the file may hold).
  problems.Try([&] {
    const ConfigNode n = root.Child("engine");
    w.engine_id = n.AsString();
    w.engine = registry.FindEngine(w.engine_id);
    if (!w.engine) n.Fail("unknown engine '" + w.engine_id + "' (known: " + registry.EngineIds() + ")");
  });
  problems.Try([&] {
    std::vector<std::string> keys = {"name",   "description", "engine",     "arena", "nest",
                                      "robots", "layout",      "evaluation", "errors", "plugins"};
    if (w.engine) {
      for (const std::string& k : w.engine->WorldSections()) keys.push_back(k);
    }
    root.ExpectKeys(keys);
  });
  for (const char* k : {"name", "description"}) {
    problems.Try([&] { root.GetString(k, ""); });
  }
  // Plug-in libraries: loaded before the world is read (formica does it; a
  // program reading worlds itself calls LoadPlugin, core/plugin_loader.h).
  problems.Try([&] {
    auto list = root.Find("plugins");
    if (!list) return;
    if (!list->IsSequence()) list->Fail(kPluginsListExpected);
    for (const ConfigNode& e : list->Elements()) {
      problems.Try([&] {
        const std::string path = CanonicalPluginPath(ResolvePluginEntry(e.AsString(), root.file()));
        if (registry.FindPlugin(path) == nullptr) {
          e.Fail("plug-in " + path + " is not loaded (load a world's plugins: before reading it: LoadPlugin, "
                 "core/plugin_loader.h)");
        }
      });
    }
  });

  // Arena.
  problems.Try([&] {
    auto arena = root.Find("arena");
    if (!arena) return;
    arena->ExpectKeys({"cells", "size_m"});
    problems.Try([&] {
      if (auto c = arena->Find("cells")) {
        const long long v = c->AsInt();
        if (v < 3 || v > 10000) c->Fail("must be in [3, 10000] (got " + std::to_string(v) + ")");
        w.arena.cells = static_cast<int>(v);
      }
    });
    problems.Try([&] {
      if (auto s = arena->Find("size_m")) {
        const double v = s->AsDouble();
        if (!(v >= kMinArenaM && v <= kMaxArenaM)) {
          s->Fail("must be in [" + FormatDouble(kMinArenaM) + ", " + FormatDouble(kMaxArenaM) + "] m (got " +
                  FormatDouble(v) + ")");
        }
        w.arena.size_m = v;
      }
    });
  });
  w.arena.nest = Cell{w.arena.cells / 2, w.arena.cells / 2};

  // Nest.
  problems.Try([&] {
    auto nest = root.Find("nest");
    if (!nest) return;
    nest->ExpectKeys({"cell"});
    if (auto c = nest->Find("cell")) {
      const Cell cell = ReadCell(*c);
      if (!w.arena.InGrid(cell)) {
        const std::string got = "[" + std::to_string(cell.x) + ", " + std::to_string(cell.y) + "]";
        auto cells = root.Find("arena") ? root.Child("arena").Find("cells") : std::nullopt;
        if (cells && &Blame(*c, *cells) == &*cells) {
          throw ConfigError(cells->Location(), "arena.cells",
                            std::to_string(w.arena.cells) + " cells leave the nest cell " + got + " (" + c->Location() +
                                ") off the lattice 0.." + std::to_string(w.arena.cells - 1));
        }
        c->Fail("must lie on the arena's lattice 0.." + std::to_string(w.arena.cells - 1) + " (got " + got + ")");
      }
      w.arena.nest = cell;
    }
  });

  // Robots and controller.
  w.controller_id = registry.default_controller();
  problems.Try([&] {
    auto robots = root.Find("robots");
    if (robots) {
      robots->ExpectKeys({"count", "controller", "settings"});
      problems.Try([&] {
        if (auto c = robots->Find("count")) {
          const long long v = c->AsInt();
          if (v < 1 || v > 100000) c->Fail("must be in [1, 100000] (got " + std::to_string(v) + ")");
          w.robots = static_cast<int>(v);
        }
      });
      if (auto c = robots->Find("controller")) {
        w.controller_id = c->AsString();
        w.controller = registry.FindController(w.controller_id);
        if (!w.controller) {
          c->Fail("unknown controller '" + w.controller_id + "' (known: " + registry.ControllerIds() + ")");
        }
      }
    }
    if (!w.controller) {
      if (w.controller_id.empty()) root.Fail("robots.controller: missing, and no default controller is declared");
      w.controller = registry.FindController(w.controller_id);
      if (!w.controller) root.Fail("robots.controller: the default controller '" + w.controller_id + "' is not registered");
    }
  });

  // The controller's fixed settings (robots.settings), against its declarations.
  problems.Try([&] {
    if (!w.controller) return;
    auto robots = root.Find("robots");
    std::optional<ConfigNode> node;
    if (robots && robots->IsMap()) node = robots->Find("settings");
    w.settings = ReadSettings(node ? &*node : nullptr, w.controller->settings(), w.controller_id,
                              robots ? robots->Location() : root.file());
  });

  // Layout.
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

  // Evaluation length.
  problems.Try([&] {
    auto ev = root.Find("evaluation");
    if (!ev) return;
    ev->ExpectKeys({"ticks", "duration_s"});
    // Both written: an override (--set) of one replaces the file's other; both in the
    // file (or both overridden) is an error.
    bool use_ticks = true, use_duration = true;
    if (ev->Has("ticks") && ev->Has("duration_s")) {
      const bool t_set = ev->Child("ticks").Location().rfind("--set", 0) == 0;
      const bool d_set = ev->Child("duration_s").Location().rfind("--set", 0) == 0;
      if (t_set == d_set) ev->Child("duration_s").Fail("set either evaluation.ticks or evaluation.duration_s, not both");
      use_ticks = t_set;
      use_duration = d_set;
    }
    if (auto t = ev->Find("ticks"); t && use_ticks) {
      const long long v = t->AsInt();
      const long long max_ticks = std::llround(SecondsToTicks(kMaxDurationS));
      if (v < 1 || v > max_ticks) {
        t->Fail("must be in [1, " + std::to_string(max_ticks) + "] ticks (at most " + FormatDouble(kMaxDurationS) +
                " s; got " + std::to_string(v) + ")");
      }
      w.duration_s = TicksToSeconds(static_cast<double>(v));
      w.duration_location = t->Location();
      w.duration_key = "evaluation.ticks";
    }
    if (auto d = ev->Find("duration_s"); d && use_duration) {
      const double v = d->AsDouble();
      if (!(v > 0 && v <= kMaxDurationS)) {
        d->Fail("must be > 0 and <= " + FormatDouble(kMaxDurationS) + " s (got " + FormatDouble(v) + ")");
      }
      w.duration_s = v;
      w.duration_location = d->Location();
      w.duration_key = "evaluation.duration_s";
    }
  });

  // Error models.
  problems.Try([&] {
    auto er = root.Find("errors");
    if (!er) return;
    er->ExpectKeys({"positional_sigma_cells", "positional_sigma_m", "detection_miss_rate", "neighbour_miss_rate",
                    "localisation", "travel"});
    // Both readings written: an override of one replaces the file's other (as for the
    // evaluation length); both in the file (or both overridden) is an error.
    bool use_cells = true, use_metres = true;
    if (er->Has("positional_sigma_cells") && er->Has("positional_sigma_m")) {
      const bool c_set = er->Child("positional_sigma_cells").Location().rfind("--set", 0) == 0;
      const bool m_set = er->Child("positional_sigma_m").Location().rfind("--set", 0) == 0;
      if (c_set == m_set) {
        problems.Add(er->Child("positional_sigma_m")
                         .Error("set exactly one of errors.positional_sigma_cells and "
                                "errors.positional_sigma_m, not both"));
      } else {
        use_cells = c_set;
        use_metres = m_set;
      }
    }
    problems.Try([&] {
      if (auto s = er->Find("positional_sigma_cells"); s && use_cells) {
        const double v = s->AsDouble();
        if (v < 0) s->Fail("must be >= 0 (got " + FormatDouble(v) + ")");
        if (v > kMaxSigmaCells) s->Fail("must be at most " + FormatDouble(kMaxSigmaCells) + " cells (got " + FormatDouble(v) + ")");
        w.errors.positional_sigma_cells = v;
        w.errors.sigma_reading = ErrorSpec::SigmaReading::kCells;
      }
    });
    problems.Try([&] {
      if (auto s = er->Find("positional_sigma_m"); s && use_metres) {
        const double v = s->AsDouble();
        if (v < 0) s->Fail("must be >= 0 (got " + FormatDouble(v) + ")");
        if (!(v / w.arena.cell_m() <= kMaxSigmaCells)) {
          s->Fail(FormatDouble(v) + " m is " + FormatDouble(v / w.arena.cell_m()) + " cells of " +
                  FormatDouble(w.arena.cell_m()) + " m; at most " + FormatDouble(kMaxSigmaCells) + " cells");
        }
        w.errors.positional_sigma_cells = v / w.arena.cell_m();
        w.errors.sigma_reading = ErrorSpec::SigmaReading::kMetres;
      }
    });
    problems.Try([&] {
      if (auto d = er->Find("detection_miss_rate")) {
        const double v = d->AsDouble();
        if (v < 0 || v >= 1) d->Fail("must be in [0, 1) (got " + FormatDouble(v) + ")");
        w.errors.detection_miss_rate = v;
      }
    });
    problems.Try([&] {
      if (auto d = er->Find("neighbour_miss_rate")) {
        const double v = d->AsDouble();
        if (v < 0 || v >= 1) d->Fail("must be in [0, 1) (got " + FormatDouble(v) + ")");
        w.errors.neighbour_miss_rate = v;
        w.errors.neighbour_miss_given = true;
      }
    });
    for (const auto& [model, out] : {std::pair{"localisation", &w.errors.localisation}, std::pair{"travel", &w.errors.travel}}) {
      problems.Try([&] {
        if (auto m = er->Find(model)) ReadDistanceError(*m, *out, problems);
      });
    }
    // The measured model replaces the σ: both at once would perturb twice.
    problems.Try([&] {
      if (!w.errors.localisation.on && !w.errors.travel.on) return;
      if (w.errors.positional_sigma_cells <= 0) return;
      for (const char* key : {"positional_sigma_cells", "positional_sigma_m"}) {
        if (auto s = er->Find(key)) {
          s->Fail("a positional sigma above 0 cannot be combined with errors.localisation or errors.travel (the "
                  "measured model replaces it); set it to 0 or remove the models");
        }
      }
    });
  });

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
