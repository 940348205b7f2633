#pragma once
/// @file
/// The plug-in registry: engines, controllers and layouts by string id. It is
/// an ordinary object made by whoever needs it (no global instance).

#include <memory>
#include <string>
#include <vector>

#include "core/engine.h"
#include "core/plugin.h"

namespace formica {

class Registry {
 public:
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

  /// Comma-separated ids, for error messages.
  std::string EngineIds() const;
  std::string ControllerIds() const;
  std::string LayoutIds() const;

 private:
  std::vector<std::unique_ptr<Engine>> engines_;
  std::vector<std::unique_ptr<ControllerPlugin>> controllers_;
  std::vector<std::unique_ptr<LayoutPlugin>> layouts_;
};

}  // namespace formica
