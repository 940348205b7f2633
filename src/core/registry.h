#pragma once
/// @file
/// The plug-in registry: engines, controllers and layouts by string id, with
/// where each came from ("built-in", or the canonical path of the plug-in library
/// that registered it), and the plug-in libraries loaded into it. It is an
/// ordinary object made by whoever needs it (no global instance).

#include <memory>
#include <string>
#include <vector>

#include "core/engine.h"
#include "core/plugin.h"

namespace formica {

/// Where an entry came from when it was not loaded from a plug-in library.
inline constexpr const char* kBuiltinOrigin = "built-in";

/// A plug-in library loaded into a registry (core/plugin_loader.h).
struct LoadedPlugin {
  std::string path;  ///< canonical path of the library file
  std::string name;  ///< the name its entry point gives
  std::string hash;  ///< FNV-1a of the file's bytes, 16 hex digits (for manifests)
};

class Registry {
 public:
  /// Each Add refuses (ConfigError located at the current origin, naming the id
  /// and where the first came from) an id already registered for that kind, and
  /// an empty id; a controller's parameter declarations are checked too (see
  /// ParameterDeclarationProblem). The entry's origin is origin().
  void Add(std::unique_ptr<Engine> engine);
  void Add(std::unique_ptr<ControllerPlugin> controller);
  void Add(std::unique_ptr<LayoutPlugin> layout);

  /// Lookups; nullptr if absent.
  const Engine* FindEngine(const std::string& id) const;
  const ControllerPlugin* FindController(const std::string& id) const;
  const LayoutPlugin* FindLayout(const std::string& id) const;

  const std::vector<std::unique_ptr<Engine>>& engines() const { return engines_; }
  const std::vector<std::unique_ptr<ControllerPlugin>>& controllers() const { return controllers_; }
  const std::vector<std::unique_ptr<LayoutPlugin>>& layouts() const { return layouts_; }

  /// Where a registered entry came from: kBuiltinOrigin or a plug-in's path ("" if
  /// the pointer is not one of this registry's).
  std::string Origin(const Engine* engine) const;
  std::string Origin(const ControllerPlugin* controller) const;
  std::string Origin(const LayoutPlugin* layout) const;

  /// Records a new origin for a registered controller (one whose code was replaced in
  /// place: a Python class registered again); `c` must be one of this registry's.
  void SetOrigin(const ControllerPlugin* c, std::string origin);

  /// The origin given to entries added from now on (the plug-in loader sets it
  /// while a library registers); kBuiltinOrigin at first.
  const std::string& origin() const { return origin_; }
  void set_origin(std::string origin) { origin_ = std::move(origin); }

  /// Moves every entry of `other` (with its origin) into this registry, all or
  /// nothing: throws ConfigError, adding none, if an id of `other` is already
  /// registered here.
  void Merge(Registry&& other);

  /// The plug-in libraries loaded, in load order.
  const std::vector<LoadedPlugin>& plugins() const { return plugins_; }
  void AddLoadedPlugin(LoadedPlugin plugin) { plugins_.push_back(std::move(plugin)); }
  /// The loaded library with this canonical path; nullptr if none.
  const LoadedPlugin* FindPlugin(const std::string& canonical_path) const;

  /// The controller and layout a world runs when it names none (`robots.controller`,
  /// `layout.type`), as the program that made the registry declared them (formica's
  /// built-ins: app/builtins.cc); empty: none, and such a world is refused. Merge keeps
  /// this registry's.
  void SetDefaults(std::string controller, std::string layout) {
    default_controller_ = std::move(controller);
    default_layout_ = std::move(layout);
  }
  const std::string& default_controller() const { return default_controller_; }
  const std::string& default_layout() const { return default_layout_; }

  /// Comma-separated ids, for error messages.
  std::string EngineIds() const;
  std::string ControllerIds() const;
  std::string LayoutIds() const;

 private:
  std::vector<std::unique_ptr<Engine>> engines_;
  std::vector<std::unique_ptr<ControllerPlugin>> controllers_;
  std::vector<std::unique_ptr<LayoutPlugin>> layouts_;
  // origins, parallel to the vectors above
  std::vector<std::string> engine_origins_;
  std::vector<std::string> controller_origins_;
  std::vector<std::string> layout_origins_;
  std::string default_controller_, default_layout_;
  std::string origin_ = kBuiltinOrigin;
  std::vector<LoadedPlugin> plugins_;
};

/// What is wrong with a controller's parameter declarations ("" if nothing): an
/// empty name, a name declared twice, an initial range that is not finite, is
/// inverted or reaches below 0 (genome values are >= 0), or an exponential rate
/// that is not a finite positive number. Names the parameter and why.
std::string ParameterDeclarationProblem(const std::vector<ParameterSpec>& specs);

}  // namespace formica
