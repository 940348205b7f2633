#include "core/schema.h"

#include <cmath>

namespace formica {

namespace {
bool Finite(double v) { return std::isfinite(v) && std::fabs(v) < 9e18; }  // (an integer's "no bound")

std::string Num(double v, bool integer) {
  return integer ? std::to_string(std::llround(v)) : FormatDouble(v);
}
}  // namespace

bool Interval::Contains(double v) const {
  const bool above_lo = open_lo ? v > lo : v >= lo;
  const bool below_hi = open_hi ? v < hi : v <= hi;
  return above_lo && below_hi;
}

std::string Interval::Requirement(bool integer) const {
  const bool has_lo = Finite(lo), has_hi = Finite(hi);
  if (has_lo && has_hi && integer) {
    return "in [" + Num(lo, true) + ", " + Num(hi, true) + "]";
  }
  const std::string low = std::string(open_lo ? "> " : ">= ") + Num(lo, integer);
  const std::string high = std::string(open_hi ? "< " : "<= ") + Num(hi, integer);
  if (has_lo && has_hi) return low + " and " + high;
  if (has_lo) return low;
  if (has_hi) return high;
  return "a finite number";
}

std::string Interval::Text(bool integer) const {
  const bool has_lo = Finite(lo), has_hi = Finite(hi);
  if (has_lo && has_hi) {
    return std::string(open_lo ? "(" : "[") + Num(lo, integer) + ", " + Num(hi, integer) + (open_hi ? ")" : "]");
  }
  if (has_lo) return std::string(open_lo ? "> " : ">= ") + Num(lo, integer);
  if (has_hi) return std::string(open_hi ? "< " : "<= ") + Num(hi, integer);
  return "";
}

const char* KeyTypeName(KeyType type) {
  switch (type) {
    case KeyType::kNumber: return "number";
    case KeyType::kInteger: return "integer";
    case KeyType::kBoolean: return "boolean";
    case KeyType::kChoice: return "choice";
    case KeyType::kString: return "string";
    case KeyType::kPath: return "path";
    case KeyType::kPair: return "[x, y]";
    case KeyType::kList: return "list";
    case KeyType::kMapping: return "mapping";
  }
  return "?";
}

KeyDoc KeyInfo::Doc() const {
  std::string t = KeyTypeName(type);
  if (type == KeyType::kNumber || type == KeyType::kInteger || type == KeyType::kPair) {
    const std::string r = range.Text(type == KeyType::kInteger);
    if (!r.empty()) t += (r[0] == '[' || r[0] == '(' ? " in " : " ") + r;
  }
  if (type == KeyType::kList && !shape.empty()) t = "list of " + shape;
  if (type == KeyType::kMapping && !shape.empty()) t = "mapping " + shape;
  if (type == KeyType::kChoice) {
    t = "one of";
    for (std::size_t i = 0; i < choices.size(); ++i) t += (i ? ", " : " ") + choices[i];
  }
  std::string description = doc;
  if (!engines.empty()) {
    std::string list;
    for (const std::string& e : engines) list += (list.empty() ? "" : ", ") + e;
    description += " (" + list + " only)";
  }
  return KeyDoc{path, t, unit, fallback, description};
}

std::string KeyTableMarkdown(const std::vector<KeyDoc>& keys) {
  auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string md = "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n";
  for (const KeyDoc& d : keys) {
    md += "| `" + d.name + "` | " + cell(d.type) + " | " + cell(d.unit) + " | " + cell(d.fallback) + " | " +
          cell(d.description) + " |\n";
  }
  return md;
}

}  // namespace formica
