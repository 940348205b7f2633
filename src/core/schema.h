#pragma once
/// @file
/// One typed declaration per key of a world (or experiment) file. A part of formica declares the keys it
/// reads next to the code that uses them (the grid its clock, each sensor its own, ...):
/// path, type, unit and scale, accepted range, default, choices, the engines it applies
/// to and a line of documentation. One reader, Schema::Read, walks a file against the
/// declarations and reports every problem through a Diagnostics collector as
/// `file:line: key: message` (a `--set` override located as such); `formica plugins`,
/// `formica validate`, the Python module's world_keys() and docs/world-keys.md print the
/// same declarations (KeyDoc). After MuJoCo's schema, the single source of truth of its
/// model format, and ARGoS's sensors, each of which reads and documents its own subtree.
///
/// A reader keeps only the rules that join several keys (a drop point needs reading, the
/// rates must divide, ...): those run after Schema::Read, on the values it filled in.

#include <algorithm>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/diagnostics.h"
#include "core/plugin.h"

namespace formica {

/// The accepted values of a number: an interval, each end closed, open or absent.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool open_lo = false;
  bool open_hi = false;

  static Interval Closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]: lo itself refused, as for "> 0".
  static Interval OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }
  /// [lo, hi): hi itself refused, as for a probability below 1.
  static Interval ClosedOpen(double lo, double hi) { return {lo, hi, false, true}; }
  static Interval AtLeast(double lo) { return Closed(lo, std::numeric_limits<double>::infinity()); }
  static Interval Any() { return {}; }

  bool Contains(double v) const;
  /// What a value must be, for a message: ">= 0.01 and <= 10", "> 0", "in [1, 100]"
  /// (`integer`: the bracket form, as a count reads).
  std::string Requirement(bool integer = false) const;
  /// The interval as documentation: "[0.01, 10]", "(0, 1]", ">= 0"; "" when any number is.
  std::string Text(bool integer = false) const;
};

/// How a key's value is written.
enum class KeyType { kNumber, kInteger, kBoolean, kChoice, kString, kPath, kPair, kList, kMapping };
/// "number", "integer", "boolean", "choice", "string", "path", "[x, y]", "list", "mapping".
const char* KeyTypeName(KeyType type);

/// One key's declaration, without the code that reads it.
struct KeyInfo {
  std::string path;   ///< dotted from the file's root, e.g. "sensing.camera.rate_hz"
  KeyType type = KeyType::kNumber;
  std::string unit;   ///< SI unit or "cells", "ticks", "probability" ("" if none)
  Interval range;     ///< numbers, integers and each element of a pair
  std::vector<std::string> choices;  ///< a choice's accepted values, in the order listed
  std::string fallback;              ///< the default as text ("required" if none)
  std::vector<std::string> engines;  ///< the engines the key applies to (empty: every one)
  std::string doc;                   ///< one sentence
  bool required = false;             ///< its section, when given, must give it
  std::string shape = "";            ///< a list's items, a mapping's keys: "{count, size}" ("" none)

  /// As `formica plugins` lists it (the range and choices joined to the doc line).
  KeyDoc Doc() const;
};

/// The declarations of a set of sections of a world file, read into a T (the world's
/// WorldSpec, the physics world's PhysicsSpec, the grid's timing). Keys are read in the
/// order declared, so a key that sets other keys' defaults (physics.profile) is
/// declared before them.
template <typename T>
class Schema {
 public:
  /// Reads one key's node into the T; throws ConfigError (ConfigNode::Fail) when the
  /// value is refused.
  using Reader = std::function<void(const ConfigNode&, T&)>;
  /// The default of a key as text, from a default T.
  using Shower = std::function<std::string(const T&)>;

  struct Entry {
    KeyInfo info;
    Reader read;
    Shower show;
    std::string inapplicable;  ///< why the key is refused in the engines it does not apply to
    std::string either;        ///< the key this one excludes ("" none): see Key::Either
    std::string either_message;
  };

  /// A handle to the declaration just made, to add to it.
  class Key {
   public:
    explicit Key(Entry& e) : e_(e) {}
    /// The default as text where a default T cannot say it ("the cell size").
    Key& Fallback(std::string text) {
      e_.info.fallback = std::move(text);
      return *this;
    }
    /// The key applies to `engine` only; given to another engine it is refused with `why`.
    Key& Only(std::string engine, std::string why) {
      e_.info.engines = {std::move(engine)};
      e_.inapplicable = std::move(why);
      return *this;
    }
    /// Runs `after` on the T once the key has been read (physics.profile sets the
    /// defaults of the keys declared after it).
    Key& Then(std::function<void(T&)> after) {
      Reader read = e_.read;
      e_.read = [read, after](const ConfigNode& n, T& out) {
        read(n, out);
        after(out);
      };
      return *this;
    }
    /// This key and `other` (declared before it) are two ways to give one value: where both
    /// are given and one of them by a `--set`, that one is read and the other ignored (an
    /// override replaces the file's way); both in the file, or both set, is refused at this
    /// key with `message`.
    Key& Either(std::string other, std::string message) {
      e_.either = std::move(other);
      e_.either_message = std::move(message);
      return *this;
    }
    /// Its section, when given, must give it.
    Key& Required() {
      e_.info.required = true;
      e_.info.fallback = "required";
      return *this;
    }

   private:
    Entry& e_;
  };

  /// A number, checked against `range`, stored as value x `scale` (degrees to radians).
  Key Number(std::string path, std::function<double&(T&)> field, std::string unit, Interval range, std::string doc,
             double scale = 1) {
    KeyInfo info{std::move(path), KeyType::kNumber, std::move(unit), range, {}, "", {}, std::move(doc)};
    const std::string unit_text = Unit(info.unit);
    return Add(std::move(info),
               [field, range, scale, unit_text](const ConfigNode& n, T& out) {
                 const double v = n.AsDouble();
                 if (!range.Contains(v)) {
                   n.Fail("must be " + range.Requirement() + unit_text + " (got " + FormatDouble(v) + ")");
                 }
                 field(out) = v * scale;
               },
               [field, scale](const T& d) {
                 T copy = d;
                 return FormatDouble(field(copy) / scale);
               });
  }

  /// An integer in [lo, hi], stored in an integer field of any width (`field`: a member
  /// pointer or a callable giving the field of a T).
  template <typename F>
  Key Integer(std::string path, F field, std::string unit, long long lo, long long hi, std::string doc) {
    using I = std::remove_reference_t<std::invoke_result_t<F, T&>>;
    const Interval range = Interval::Closed(static_cast<double>(lo), static_cast<double>(hi));
    KeyInfo info{std::move(path), KeyType::kInteger, std::move(unit), range, {}, "", {}, std::move(doc)};
    return Add(std::move(info),
               [field, lo, hi, range](const ConfigNode& n, T& out) {
                 const long long v = n.AsInt();
                 if (v < lo || v > hi) n.Fail("must be " + range.Requirement(true) + " (got " + std::to_string(v) + ")");
                 std::invoke(field, out) = static_cast<I>(v);
               },
               [field](const T& d) {
                 T copy = d;
                 return std::to_string(std::invoke(field, copy));
               });
  }

  /// true or false.
  Key Boolean(std::string path, std::function<bool&(T&)> field, std::string doc) {
    KeyInfo info{std::move(path), KeyType::kBoolean, "", {}, {}, "", {}, std::move(doc)};
    return Add(std::move(info), [field](const ConfigNode& n, T& out) { field(out) = n.AsBool(); },
               [field](const T& d) {
                 T copy = d;
                 return std::string(field(copy) ? "true" : "false");
               });
  }

  /// One of the named values; another is refused as "unknown WHAT 'v' (known: a, b)", WHAT
  /// the key's last name unless `what` is given.
  template <typename F, typename E = std::remove_reference_t<std::invoke_result_t<F, T&>>>
  Key Choice(std::string path, F field, std::vector<std::pair<std::string, E>> choices, std::string doc,
             std::string what = "") {
    KeyInfo info{path, KeyType::kChoice, "", {}, {}, "", {}, std::move(doc)};
    for (const auto& c : choices) info.choices.push_back(c.first);
    if (what.empty()) what = path.substr(path.rfind('.') + 1);
    return Add(std::move(info),
               [field, choices, what](const ConfigNode& n, T& out) { std::invoke(field, out) = Pick(n, what, choices); },
               [field, choices](const T& d) {
                 T copy = d;
                 for (const auto& c : choices) {
                   if (c.second == std::invoke(field, copy)) return c.first;
                 }
                 return std::string("?");
               });
  }

  /// Free text.
  Key String(std::string path, std::function<std::string&(T&)> field, std::string doc) {
    KeyInfo info{std::move(path), KeyType::kString, "", {}, {}, "", {}, std::move(doc)};
    return Add(std::move(info), [field](const ConfigNode& n, T& out) { field(out) = n.AsString(); },
               [field](const T& d) {
                 T copy = d;
                 const std::string v = field(copy);
                 return v.empty() ? std::string("\"\"") : v;
               });
  }

  /// A key read by code of its own (a path that must exist, a pair, a list of items):
  /// `info` documents it, `read` reads and checks it; its default is info.fallback, or
  /// what `show` makes of a default T.
  Key Custom(KeyInfo info, Reader read, Shower show = nullptr) {
    if (!show) show = [fallback = info.fallback](const T&) { return fallback; };
    if (!info.fallback.empty() && show) info.fallback.clear();
    return Add(std::move(info), std::move(read), std::move(show));
  }

  /// A key the reader's own rules read, because its value joins others or the registry
  /// (robots.settings against the controller's declarations, layout.type choosing the
  /// plug-in that reads its section): declared for the reference and the unknown-key check.
  Key Joined(KeyInfo info) {
    return Custom(std::move(info), [](const ConfigNode&, T&) {});
  }

  /// A section whose other keys are a plug-in's (layout:, read by the layout's Configure):
  /// its keys are not checked against these declarations.
  void OpenSection(std::string path) { open_.push_back(std::move(path)); }

  /// Reads every declared key that `root` gives into `out`, in declaration order, each
  /// problem into `problems`: a section that is not a mapping; a key no declaration names
  /// (in each declared section; at the root too when keys are declared there, where
  /// `more_root_keys` are allowed besides); a required key missing from its section; a
  /// key given to an engine it does not apply to (`engine`); and what each key's reader
  /// refuses.
  void Read(const ConfigNode& root, T& out, Diagnostics& problems, const std::string& engine = "",
            const std::vector<std::string>& more_root_keys = {}) const {
    for (const std::string& section : Sections()) {
      problems.Try([&] {
        const std::optional<ConfigNode> n = At(root, section);
        if (!n) return;
        n->RequireMap();
        std::vector<std::string> allowed = Children(section);
        if (section.empty()) allowed.insert(allowed.end(), more_root_keys.begin(), more_root_keys.end());
        if (std::find(open_.begin(), open_.end(), section) == open_.end()) n->ExpectKeys(allowed);
      });
    }
    for (const Entry& e : entries_) {
      problems.Try([&] {
        const std::size_t dot = e.info.path.rfind('.');
        const std::string parent = dot == std::string::npos ? "" : e.info.path.substr(0, dot);
        const std::optional<ConfigNode> section = At(root, parent);
        if (!section || !section->IsMap()) return;
        const std::optional<ConfigNode> n = section->Find(e.info.path.substr(dot + 1));
        if (!n) {
          if (e.info.required) section->Child(e.info.path.substr(dot + 1));  // "missing required field"
          return;
        }
        if (!e.either.empty()) {
          // The pair's rule (Key::Either): the other way was declared before this one.
          const std::size_t odot = e.either.rfind('.');
          const std::optional<ConfigNode> other = section->Find(e.either.substr(odot + 1));
          if (other && other->FromOverride() == n->FromOverride()) n->Fail(e.either_message);
          if (other && other->FromOverride()) return;  // the override's way wins
        }
        if (IgnoredBy(*section, e.info.path)) return;
        if (!engine.empty() && !e.info.engines.empty() &&
            std::find(e.info.engines.begin(), e.info.engines.end(), engine) == e.info.engines.end()) {
          n->Fail(e.inapplicable);
        }
        e.read(*n, out);
      });
    }
  }

  /// The declarations, in order.
  const std::deque<Entry>& entries() const { return entries_; }

  /// The keys as `formica plugins` lists them, the defaults those of `defaults`, each
  /// name after `prefix` (a plug-in's keys, read from its section: "layout.").
  std::vector<KeyDoc> Docs(const T& defaults = T{}, const std::string& prefix = "") const {
    std::vector<KeyDoc> out;
    for (const KeyInfo& info : Infos(defaults)) {
      out.push_back(info.Doc());
      out.back().name = prefix + out.back().name;
    }
    return out;
  }

  /// The declarations with their defaults filled in from `defaults`.
  std::vector<KeyInfo> Infos(const T& defaults = T{}) const {
    std::vector<KeyInfo> out;
    for (const Entry& e : entries_) {
      out.push_back(e.info);
      if (out.back().fallback.empty()) out.back().fallback = e.show(defaults);
      if (out.back().required) out.back().fallback = e.info.fallback.empty() ? "required" : e.info.fallback;
    }
    return out;
  }

  /// The node at a dotted section path ("" the root), or nullopt when it, or a section
  /// above it, is absent or not a mapping.
  static std::optional<ConfigNode> At(const ConfigNode& root, const std::string& dotted) {
    if (dotted.empty()) return root;
    if (!root.IsMap()) return std::nullopt;
    const std::size_t dot = dotted.find('.');
    const std::optional<ConfigNode> next = root.Find(dotted.substr(0, dot));
    if (!next || dot == std::string::npos) return next;
    return At(*next, dotted.substr(dot + 1));
  }

  /// Reads a choice's node: the value paired with its name, or "unknown WHAT 'v' (known: ...)".
  template <typename E>
  static E Pick(const ConfigNode& n, const std::string& what, const std::vector<std::pair<std::string, E>>& choices) {
    const std::string v = n.AsString();
    std::string known;
    for (const auto& [name, value] : choices) {
      if (v == name) return value;
      known += (known.empty() ? "" : ", ") + name;
    }
    n.Fail("unknown " + what + " '" + v + "' (known: " + known + ")");
  }

 private:
  static std::string Unit(const std::string& unit) {
    return unit.empty() || unit == "probability" ? std::string() : " " + unit;
  }

  // Whether the key is the file's way of a pair (Key::Either) that a --set of the other
  // way replaces.
  bool IgnoredBy(const ConfigNode& section, const std::string& path) const {
    for (const Entry& e : entries_) {
      if (e.either != path) continue;
      const std::optional<ConfigNode> mine = section.Find(path.substr(path.rfind('.') + 1));
      const std::optional<ConfigNode> other = section.Find(e.info.path.substr(e.info.path.rfind('.') + 1));
      if (mine && other && other->FromOverride() && !mine->FromOverride()) return true;
    }
    return false;
  }

  Key Add(KeyInfo info, Reader read, Shower show) {
    entries_.push_back(Entry{std::move(info), std::move(read), std::move(show), "", "", ""});
    return Key(entries_.back());
  }

  // Every section the declarations name, parents first: "" when a key lies at the root,
  // then each proper prefix of a key's path.
  std::vector<std::string> Sections() const {
    std::vector<std::string> out;
    auto add = [&](const std::string& s) {
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    };
    for (const Entry& e : entries_) {
      const std::string& p = e.info.path;
      if (p.find('.') == std::string::npos) add("");
      for (std::size_t dot = p.find('.'); dot != std::string::npos; dot = p.find('.', dot + 1)) add(p.substr(0, dot));
    }
    return out;
  }

  // The names a section holds: its keys' last names and its sub-sections' names.
  std::vector<std::string> Children(const std::string& section) const {
    std::vector<std::string> out;
    const std::string prefix = section.empty() ? "" : section + ".";
    for (const Entry& e : entries_) {
      const std::string& p = e.info.path;
      if (p.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string rest = p.substr(prefix.size());
      const std::string name = rest.substr(0, rest.find('.'));
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    }
    return out;
  }

  std::vector<std::string> open_;  // OpenSection
  std::deque<Entry> entries_;  // a deque: a Key handle stays valid as more are declared
};

/// Keys as a Markdown table (key, type and accepted values, unit, default, meaning), in
/// order; `formica plugins --format markdown` prints one per section (docs/world-keys.md).
std::string KeyTableMarkdown(const std::vector<KeyDoc>& keys);

}  // namespace formica
