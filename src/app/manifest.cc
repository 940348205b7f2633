#include "app/manifest.h"

#include <chrono>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "core/hash.h"
#include "core/io.h"

namespace formica {

namespace internal {
std::string BuiltVersion();  // generated at build time (cmake/version.cmake)
}  // namespace internal

std::string FormicaVersion() { return internal::BuiltVersion(); }

namespace {
std::vector<LoadedPlugin>& ManifestPlugins() {
  static std::vector<LoadedPlugin> plugins;
  return plugins;
}

std::string NowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream os;
  os << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return os.str();
}
}  // namespace

void RecordPluginsInManifests(const std::vector<LoadedPlugin>& plugins) { ManifestPlugins() = plugins; }

nlohmann::json MakeManifest(const std::vector<std::string>& argv, std::uint64_t seed,
                            const std::vector<ManifestInput>& inputs, const nlohmann::json& extra) {
  nlohmann::json m;
  m["formica_version"] = FormicaVersion();
  m["command"] = argv;
  m["seed"] = seed;
  m["started_utc"] = NowUtc();
  nlohmann::json in = nlohmann::json::array();
  for (const ManifestInput& i : inputs) {
    nlohmann::json e;
    e["role"] = i.role;
    e["path"] = i.path;
    e["fnv1a64"] = Hex64(Fnv1a(ReadFile(i.path)));
    in.push_back(e);
  }
  m["inputs"] = in;
  if (!ManifestPlugins().empty()) {
    nlohmann::json plugins = nlohmann::json::array();
    for (const LoadedPlugin& p : ManifestPlugins()) plugins.push_back({{"path", p.path}, {"name", p.name}, {"fnv1a64", p.hash}});
    m["plugins"] = plugins;
  }
  for (auto it = extra.begin(); it != extra.end(); ++it) m[it.key()] = it.value();
  return m;
}

}  // namespace formica
