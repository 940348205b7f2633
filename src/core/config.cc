#include "core/config.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/depthguard.h>

#include "core/diagnostics.h"

namespace formica {

namespace {

// Splits a dotted path into its keys.
std::vector<std::string> SplitPath(std::string_view path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : path) {
    if (ch == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  parts.push_back(cur);
  return parts;
}

// Applies one override to a loaded tree, creating mappings on the way.
void ApplyOverride(YAML::Node root, const ConfigOverride& o, const std::string& file) {
  const std::vector<std::string> parts = SplitPath(o.path);
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!cur.IsMap()) {
      std::string parent;
      for (std::size_t k = 0; k < i; ++k) parent += (k ? "." : "") + parts[k];
      throw ConfigError("--set " + o.path + "=" + o.value, o.path,
                        "'" + (parent.empty() ? std::string("the file") : parent) + "' in " + file +
                            " is not a mapping, so it has no key '" + parts[i] + "'");
    }
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    cur.reset(next);
  }
  if (!cur.IsMap()) {
    throw ConfigError("--set " + o.path + "=" + o.value, o.path,
                      "the parent of this key is not a mapping in " + file);
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + o.path + "=" + o.value, o.path,
                      "value is not valid YAML: " + std::string(e.msg));
  }
  cur[parts.back()] = value;
}

// "file:line" of a parsed node (just the file when it has no position).
std::string At(const std::string& name, const YAML::Mark& mark) {
  return mark.is_null() || mark.line < 0 ? name : name + ":" + std::to_string(mark.line + 1);
}

// Checks what yaml-cpp accepts silently: a key given twice in one mapping (it would
// keep one of them) and nesting deeper than any formica file needs. An aliased
// mapping is walked once.
void CheckTree(const YAML::Node& node, const std::string& name, int depth, std::set<int>& walked,
               Diagnostics& problems) {
  if (!node.IsMap() && !node.IsSequence()) return;
  if (depth > kMaxYamlDepth) {
    throw ConfigError(At(name, node.Mark()), "",
                      "nested more than " + std::to_string(kMaxYamlDepth) + " levels deep");
  }
  if (!walked.insert(node.Mark().pos).second) return;
  if (node.IsSequence()) {
    for (const YAML::Node& e : node) CheckTree(e, name, depth + 1, walked, problems);
    return;
  }
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (it->first.IsScalar()) {
      const std::string key = it->first.Scalar();
      const auto [at, fresh] = first_line.emplace(key, it->first.Mark().line + 1);
      if (!fresh) {
        problems.Add(At(name, it->first.Mark()), key,
                     "duplicate key (first given at line " + std::to_string(at->second) + ")");
      }
    }
    CheckTree(it->second, name, depth + 1, walked, problems);
  }
}

ConfigNode Finish(YAML::Node root, const std::string& name,
                  const std::vector<ConfigOverride>& overrides) {
  auto source = std::make_shared<ConfigSource>();
  source->file = name;
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const ConfigOverride& o : overrides) {
    ApplyOverride(root, o, name);
    source->overrides.emplace_back(o.path, o.value);
  }
  return ConfigNode(root, source, "");
}

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  return "nothing";
}

}  // namespace

ConfigOverride ConfigOverride::Parse(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ConfigError("--set " + std::string(text), "",
                      "expected key=value, e.g. errors.positional_sigma_cells=4.5");
  }
  ConfigOverride o{std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
  for (const std::string& part : SplitPath(o.path)) {
    if (part.empty()) {
      throw ConfigError("--set " + std::string(text), o.path, "key has an empty component");
    }
  }
  return o;
}

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const ConfigSource> source,
                       std::string path)
    : node_(node), source_(std::move(source)), path_(std::move(path)) {
  if (node_.IsDefined() && node_.Mark().line >= 0 && node_.Mark().pos >= 0) line_ = node_.Mark().line;
}

std::string ReadInputFile(const std::string& path) {
  constexpr std::uintmax_t kMiB = 1u << 20;
  const std::string limit = std::to_string(kMaxInputFileBytes / kMiB) + " MiB";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw ConfigError(path, "", std::string("cannot read the file: cannot open it (") + std::strerror(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) throw ConfigError(path, "", "is a directory, not a regular file");
  if (!S_ISREG(st.st_mode)) throw ConfigError(path, "", "is not a regular file (a device, pipe or socket)");
  const auto too_large = [&](std::uintmax_t bytes) {
    return ConfigError(path, "", "is larger than " + limit + " (" + std::to_string(bytes) +
                                     " bytes); formica reads input files of at most " + limit);
  };
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxInputFileBytes) throw too_large(st.st_size);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path, "", std::string("cannot read the file: cannot open it (") + std::strerror(errno) + ")");
  }
  // Read in chunks, at most one byte past the limit: the file may have grown since
  // stat (a buffer of the limit's size would cost every command a zeroed 64 MiB).
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size) + 1);
  char chunk[1 << 16];
  while (text.size() <= kMaxInputFileBytes) {
    const auto want = static_cast<std::size_t>(std::min<std::uintmax_t>(sizeof chunk, kMaxInputFileBytes + 1 - text.size()));
    in.read(chunk, static_cast<std::streamsize>(want));
    if (in.bad()) throw ConfigError(path, "", std::string("cannot read the file: ") + std::strerror(errno));
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (in.eof()) break;
  }
  if (text.size() > kMaxInputFileBytes) throw too_large(text.size());
  return text;
}

ConfigNode ConfigNode::LoadFile(const std::string& file,
                                const std::vector<ConfigOverride>& overrides) {
  return LoadString(ReadInputFile(file), file, overrides);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& name,
                                  const std::vector<ConfigOverride>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ConfigError(At(name, e.mark), "", "nested more than " + std::to_string(kMaxYamlDepth) + " levels deep");
  } catch (const YAML::Exception& e) {
    throw ConfigError(At(name, e.mark), "", "malformed YAML: " + e.msg);
  }
  Diagnostics problems;
  std::set<int> walked;
  problems.Try([&] { CheckTree(root, name, 0, walked, problems); });
  problems.ThrowIfAny();
  return Finish(root, name, overrides);
}

std::string ConfigNode::Location() const {
  for (const auto& [p, v] : source_->overrides) {
    if (path_ == p || path_.rfind(p + ".", 0) == 0 || path_.rfind(p + "[", 0) == 0) return "--set " + p + "=" + v;
  }
  // A node with no place in the file that leads to an override was made by it
  // (`--set bogus.key=1` makes the mapping `bogus`).
  if (line_ < 0) {
    for (const auto& [p, v] : source_->overrides) {
      if (!path_.empty() && p.rfind(path_ + ".", 0) == 0) return "--set " + p + "=" + v;
    }
  }
  if (line_ >= 0) return source_->file + ":" + std::to_string(line_ + 1);
  return source_->file;
}

ConfigError ConfigNode::Error(const std::string& message) const {
  return ConfigError(Location(), path_, message);
}

void ConfigNode::Fail(const std::string& message) const { throw Error(message); }

void ConfigNode::RequireMap() const {
  if (!node_.IsMap()) Fail("expected a mapping of keys, got " + Describe(node_));
}

void ConfigNode::ExpectKeys(std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> v(allowed.begin(), allowed.end());
  ExpectKeys(v);
}

void ConfigNode::ExpectKeys(const std::vector<std::string>& allowed) const {
  RequireMap();
  Diagnostics problems;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ConfigNode at(it->first, source_, ChildPath(key));
      problems.Add(at.Error("unknown key (expected one of: " + list + ")"));
    }
  }
  problems.ThrowIfAny();
}

bool ConfigNode::Has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined();
}

std::string ConfigNode::ChildPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::optional<ConfigNode> ConfigNode::Find(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  ConfigNode child(node_[std::string(key)], source_, ChildPath(key));
  if (child.line_ < 0) child.line_ = line_;
  return child;
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  RequireMap();
  auto c = Find(key);
  if (!c) ConfigNode(node_, source_, ChildPath(key)).Fail("missing required field");
  return *c;
}

std::vector<ConfigNode> ConfigNode::Elements() const {
  if (!node_.IsSequence()) Fail("expected a list, got " + Describe(node_));
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], source_, path_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<std::string> ConfigNode::Keys() const {
  RequireMap();
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.as<std::string>());
  return out;
}

double ConfigNode::AsDouble() const {
  if (!node_.IsScalar()) Fail("expected a number, got " + Describe(node_));
  const std::string& s = node_.Scalar();
  double v = 0;
  std::string t = s;
  // YAML spellings of the special values.
  if (t == ".nan" || t == ".NaN" || t == ".NAN" || t == "nan" || t == "NaN") {
    Fail("must be a finite number (got " + s + ")");
  }
  if (t == ".inf" || t == "+.inf" || t == "-.inf" || t == ".Inf" || t == "-.Inf" || t == "inf" ||
      t == "-inf" || t == "+inf") {
    Fail("must be a finite number (got " + s + ")");
  }
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (!t.empty() && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e) Fail("expected a number, got '" + s + "'");
  if (!std::isfinite(v)) Fail("must be a finite number (got " + s + ")");
  return v;
}

long long ConfigNode::AsInt() const {
  if (!node_.IsScalar()) Fail("expected an integer, got " + Describe(node_));
  const std::string& s = node_.Scalar();
  long long v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (!s.empty() && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e) Fail("expected an integer, got '" + s + "'");
  return v;
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail("expected true or false, got " + Describe(node_));
  const std::string& s = node_.Scalar();
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  Fail("expected true or false, got '" + s + "'");
}

std::string ConfigNode::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string, got " + Describe(node_));
  return node_.Scalar();
}

double ConfigNode::GetDouble(std::string_view key, double fallback) const {
  auto c = Find(key);
  return c ? c->AsDouble() : fallback;
}
long long ConfigNode::GetInt(std::string_view key, long long fallback) const {
  auto c = Find(key);
  return c ? c->AsInt() : fallback;
}
std::string ConfigNode::GetString(std::string_view key, const std::string& fallback) const {
  auto c = Find(key);
  return c ? c->AsString() : fallback;
}
bool ConfigNode::GetBool(std::string_view key, bool fallback) const {
  auto c = Find(key);
  return c ? c->AsBool() : fallback;
}

std::string FormatDouble(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  (void)ec;
  return std::string(buf, ptr);
}

}  // namespace formica

namespace formica {
std::optional<double> ParseDouble(std::string_view text) {
  double v = 0;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e) return std::nullopt;
  return v;
}
}  // namespace formica
