#include "core/data_dir.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <utility>

#include "core/error.h"

namespace formica {

namespace fs = std::filesystem;

namespace {
std::string& EmbeddedDataDir() {
  static std::string dir;
  return dir;
}
}  // namespace

void SetEmbeddedDataDir(std::string dir) { EmbeddedDataDir() = std::move(dir); }

std::string DataDir() {
  if (const char* env = std::getenv("FORMICA_DATA_DIR"); env != nullptr && *env != '\0') return env;
  if (!EmbeddedDataDir().empty()) return EmbeddedDataDir();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path dir = exe.parent_path().parent_path() / "share" / "formica";
  if (fs::is_directory(dir / "worlds", ec)) return dir.string();
  return "";
}

namespace {

// The shipped files of `folder` (DataDir()-relative) whose names end in .yaml, without it.
std::vector<std::string> Names(const std::string& folder) {
  std::vector<std::string> out;
  const std::string data = DataDir();
  if (data.empty()) return out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(data) / folder, ec)) {
    if (e.path().extension() == ".yaml" && e.is_regular_file(ec)) out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string Resolve(const std::string& arg, const std::string& option, const std::string& folder, const std::string& what) {
  std::error_code ec;
  // A file, a path or a file name (NAME.yaml): taken as it is.
  if (arg.empty() || fs::exists(arg, ec) || arg.find('/') != std::string::npos || arg.ends_with(".yaml")) return arg;
  const std::string& name = arg;
  const std::string data = DataDir();
  if (data.empty()) {
    throw ConfigError(option, "", "'" + arg + "' is not a file, and no shipped " + what +
                                      " can be named: this formica has no data folder (set FORMICA_DATA_DIR, or "
                                      "install formica with cmake --install)");
  }
  const fs::path p = fs::path(data) / folder / (name + ".yaml");
  if (fs::is_regular_file(p, ec)) return p.string();
  const std::vector<std::string> names = Names(folder);
  std::vector<std::string> prefixed;
  for (const std::string& n : names) {
    if (n.rfind(name, 0) == 0) prefixed.push_back(n);
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& n : v) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (prefixed.size() > 1) {
    throw ConfigError(option, "", "'" + arg + "' is ambiguous: " + std::to_string(prefixed.size()) + " shipped " + what +
                                      "s begin with it (" + join(prefixed) + "); name one whole, or give a path");
  }
  throw ConfigError(option, "", "'" + arg + "' is neither a file nor a shipped " + what + " (shipped, in " +
                                    (fs::path(data) / folder).string() + ": " + join(names) + ")");
}

}  // namespace

std::string ResolveWorldArgument(const std::string& arg, const std::string& option) {
  return Resolve(arg, option, "worlds", "world");
}

std::string ResolveParamsArgument(const std::string& arg, const std::string& option) {
  return Resolve(arg, option, "worlds/params", "parameter file");
}

std::vector<std::string> ModelSearchPath() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("FORMICA_MODEL_PATH"); env != nullptr) {
    std::string s = env;
    std::size_t at = 0;
    while (at <= s.size()) {
      const std::size_t colon = std::min(s.find(':', at), s.size());
      if (colon > at) out.push_back(s.substr(at, colon - at));
      at = colon + 1;
    }
  }
  const std::string data = DataDir();
  if (!data.empty()) out.push_back((fs::path(data) / "models").string());
  return out;
}

}  // namespace formica
