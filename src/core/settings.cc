#include "core/settings.h"

#include <cmath>
#include <stdexcept>

#include "core/diagnostics.h"
#include "core/schema.h"

namespace formica {

namespace {

constexpr const char* kTypes[] = {"number", "integer", "boolean", "string"};

bool KnownType(const std::string& t) {
  for (const char* k : kTypes) {
    if (t == k) return true;
  }
  return false;
}

bool Numeric(const std::string& t) { return t == "number" || t == "integer"; }

std::string Bound(double v, const char* infinite) { return std::isinf(v) ? std::string(infinite) : FormatDouble(v); }

std::string Range(const SettingSpec& s) {
  std::string r = "[";
  r += Bound(s.min, "-inf");
  r += ", ";
  r += Bound(s.max, "inf");
  r += "]";
  return r;
}

// Reads one value of the declared type from `n` into `out`, checking the range.
// Throws ConfigError at `n`.
void ReadValue(const ConfigNode& n, const SettingSpec& s, Settings& out) {
  if (s.type == "number") {
    const double v = n.AsDouble();
    if (!(v >= s.min && v <= s.max)) n.Fail("must be in " + Range(s) + " (got " + FormatDouble(v) + ")");
    out.SetNumber(s.name, v);
  } else if (s.type == "integer") {
    const long long v = n.AsInt();
    const double d = static_cast<double>(v);
    if (!(d >= s.min && d <= s.max)) n.Fail("must be in " + Range(s) + " (got " + std::to_string(v) + ")");
    out.SetInteger(s.name, v);
  } else if (s.type == "boolean") {
    out.SetBoolean(s.name, n.AsBool());
  } else {
    out.SetString(s.name, n.AsString());
  }
}

// The declared default of `s` as a node (the declaration is its "file").
ConfigNode DefaultNode(const SettingSpec& s, const std::string& controller_id) {
  return ConfigNode::LoadString(s.fallback, "the default of setting " + s.name + " of controller " + controller_id);
}

}  // namespace

const Settings::Value& Settings::Get(const std::string& name, const char* type) const {
  for (const Value& v : values_) {
    if (v.name != name) continue;
    if (v.type != type) {
      throw std::invalid_argument("setting '" + name + "' is declared as a " + v.type + ", read as a " + type);
    }
    return v;
  }
  throw std::invalid_argument("setting '" + name + "' is not declared");
}

Settings::Value& Settings::Put(const std::string& name, const char* type) {
  for (Value& v : values_) {
    if (v.name == name) {
      v = Value{};
      v.name = name;
      v.type = type;
      return v;
    }
  }
  Value& v = values_.emplace_back();
  v.name = name;
  v.type = type;
  return v;
}

double Settings::Number(const std::string& name) const { return Get(name, "number").number; }
long long Settings::Integer(const std::string& name) const { return Get(name, "integer").integer; }
bool Settings::Boolean(const std::string& name) const { return Get(name, "boolean").boolean; }
const std::string& Settings::String(const std::string& name) const { return Get(name, "string").text; }

bool Settings::Has(const std::string& name) const {
  for (const Value& v : values_) {
    if (v.name == name) return true;
  }
  return false;
}

std::vector<std::string> Settings::Names() const {
  std::vector<std::string> names;
  for (const Value& v : values_) names.push_back(v.name);
  return names;
}

std::string Settings::Text(const std::string& name) const {
  for (const Value& v : values_) {
    if (v.name != name) continue;
    if (v.type == "number") return FormatDouble(v.number);
    if (v.type == "integer") return std::to_string(v.integer);
    if (v.type == "boolean") return v.boolean ? "true" : "false";
    return v.text;
  }
  throw std::invalid_argument("setting '" + name + "' is not declared");
}

void Settings::SetNumber(const std::string& name, double v) { Put(name, "number").number = v; }
void Settings::SetInteger(const std::string& name, long long v) { Put(name, "integer").integer = v; }
void Settings::SetBoolean(const std::string& name, bool v) { Put(name, "boolean").boolean = v; }
void Settings::SetString(const std::string& name, const std::string& v) { Put(name, "string").text = v; }

std::vector<std::string> SettingSpecProblems(const std::vector<SettingSpec>& specs) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const SettingSpec& s = specs[i];
    const std::string what = "setting " + std::to_string(i + 1) + " ('" + s.name + "')";
    if (s.name.empty()) out.push_back(what + ": the name is empty");
    if (s.name.find('.') != std::string::npos) out.push_back(what + ": the name contains a '.'");
    for (std::size_t j = 0; j < i; ++j) {
      if (specs[j].name == s.name && !s.name.empty()) {
        out.push_back(what + ": the name is declared twice");
        break;
      }
    }
    if (!KnownType(s.type)) {
      out.push_back(what + ": unknown type '" + s.type + "' (known: number, integer, boolean, string)");
      continue;
    }
    if (std::isnan(s.min) || std::isnan(s.max) || s.min > s.max) {
      out.push_back(what + ": the range " + Range(s) + " is empty or not a number");
      continue;
    }
    if (!Numeric(s.type) && (!std::isinf(s.min) || !std::isinf(s.max))) {
      out.push_back(what + ": a " + s.type + " has no range");
    }
    if (s.fallback == "required") continue;
    try {
      Settings scratch;
      ReadValue(DefaultNode(s, "?"), s, scratch);
    } catch (const ConfigError& e) {
      out.push_back(what + ": the default '" + s.fallback + "' is not a valid " + s.type + " (" + e.message() + ")");
    }
  }
  return out;
}

namespace {

// The settings' declarations as keys of the one schema (core/schema.h): SettingSpec is the
// plug-in interface's form of a declaration, read and documented as every key is.
Schema<Settings> SettingsSchema(const std::vector<SettingSpec>& specs) {
  Schema<Settings> schema;
  for (const SettingSpec& s : specs) {
    const KeyType type = s.type == "number"    ? KeyType::kNumber
                         : s.type == "integer" ? KeyType::kInteger
                         : s.type == "boolean" ? KeyType::kBoolean
                                               : KeyType::kString;
    schema.Custom({s.name, type, s.unit, Interval::Closed(s.min, s.max), {}, s.fallback, {}, s.description},
                  [s](const ConfigNode& n, Settings& out) { ReadValue(n, s, out); });
  }
  return schema;
}

// Copies setting `s` from `from` into `to`.
void CopySetting(const SettingSpec& s, const Settings& from, Settings& to) {
  if (s.type == "number") to.SetNumber(s.name, from.Number(s.name));
  else if (s.type == "integer") to.SetInteger(s.name, from.Integer(s.name));
  else if (s.type == "boolean") to.SetBoolean(s.name, from.Boolean(s.name));
  else to.SetString(s.name, from.String(s.name));
}

}  // namespace

Settings ReadSettings(const ConfigNode* node, const std::vector<SettingSpec>& specs,
                      const std::string& controller_id, const std::string& where) {
  Diagnostics problems;
  if (node != nullptr && specs.empty()) {
    node->Fail("controller '" + controller_id + "' declares no settings");
  }
  // The mapping's keys through the schema's reader (unknown keys, types, ranges), then every
  // setting in declaration order: the one given, else its default, else "missing".
  Settings given;
  if (node != nullptr) {
    node->RequireMap();
    SettingsSchema(specs).Read(*node, given, problems);
  }
  Settings out;
  for (const SettingSpec& s : specs) {
    problems.Try([&] {
      if (node != nullptr && node->Find(s.name)) {
        if (given.Has(s.name)) CopySetting(s, given, out);
        return;
      }
      const std::string key = "robots.settings." + s.name;
      if (s.fallback == "required") {
        throw ConfigError(node != nullptr ? node->Location() : where, key,
                          "missing required setting of controller '" + controller_id + "' (" + s.type +
                              (s.unit.empty() ? "" : ", " + s.unit) + ": " + s.description + ")");
      }
      ReadValue(DefaultNode(s, controller_id), s, out);
    });
  }
  problems.ThrowIfAny();
  return out;
}

Settings DefaultSettings(const std::vector<SettingSpec>& specs, const std::string& controller_id) {
  return ReadSettings(nullptr, specs, controller_id, "controller " + controller_id);
}

std::string DescribeSetting(const SettingSpec& s) {
  std::string line = s.name + " (" + s.type + (s.unit.empty() ? "" : ", " + s.unit) + "; default " + s.fallback;
  if (Numeric(s.type) && (!std::isinf(s.min) || !std::isinf(s.max))) line += "; in " + Range(s);
  return line + "): " + s.description;
}

}  // namespace formica
