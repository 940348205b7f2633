// The typed key schema (issue 34): one declaration per key, read and documented from it.
#include "core/schema.h"

#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace formica {
namespace {

enum class Mode { kSlow, kFast };

struct Toy {
  double speed = 0.5;
  double angle_rad = 0.1;
  int count = 3;
  bool on = true;
  Mode mode = Mode::kSlow;
  std::string label = "x";
  int derived = 0;  // set by mode: fast
};

Schema<Toy> ToySchema() {
  Schema<Toy> s;
  s.Choice("a.mode", &Toy::mode, {{"slow", Mode::kSlow}, {"fast", Mode::kFast}}, "how fast")
      .Then([](Toy& t) { t.derived = t.mode == Mode::kFast ? 7 : 0; });
  s.Number("a.speed", &Toy::speed, "m/s", Interval::OpenClosed(0, 2), "a speed");
  s.Number("a.sub.angle_deg", &Toy::angle_rad, "deg", Interval::Closed(0, 90), "an angle", std::numbers::pi / 180);
  s.Integer("a.count", &Toy::count, "", 1, 10, "a count");
  s.Boolean("b.on", &Toy::on, "on or off");
  s.String("b.label", &Toy::label, "a label").Required();
  s.Number("b.length_m", [](Toy& t) -> double& { return t.speed; }, "m", Interval::Any(), "the speed again").Only("grid", "not here");
  return s;
}

struct Read {
  Toy toy;
  std::vector<ConfigError> errors;
};

Read ReadText(const std::string& text, const std::vector<std::string>& sets = {}, const std::string& engine = "grid") {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
  Read r;
  Diagnostics problems;
  ToySchema().Read(ConfigNode::LoadString(text, "t.yaml", o), r.toy, problems, engine);
  r.errors = problems.errors();
  return r;
}

// Expects exactly one problem, at `location` on `field`, its message holding `words`.
void ExpectOne(const Read& r, const std::string& location, const std::string& field, const std::string& words) {
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].location(), location) << r.errors[0].what();
  EXPECT_EQ(r.errors[0].field(), field) << r.errors[0].what();
  EXPECT_NE(r.errors[0].message().find(words), std::string::npos) << r.errors[0].what();
}

// Tests that the reader fills every declared kind of key, scaling a number and running a
// key's follow-up (Then) once it is read.
TEST(SchemaTest, ReadsEveryKindOfKey) {
  const Read r = ReadText("a:\n  mode: fast\n  speed: 1.5\n  sub: {angle_deg: 45}\n  count: 10\nb:\n  on: false\n  label: hi\n");
  ASSERT_TRUE(r.errors.empty()) << r.errors[0].what();
  EXPECT_EQ(r.toy.mode, Mode::kFast);
  EXPECT_EQ(r.toy.derived, 7);
  EXPECT_EQ(r.toy.speed, 1.5);
  EXPECT_DOUBLE_EQ(r.toy.angle_rad, std::numbers::pi / 4);
  EXPECT_EQ(r.toy.count, 10);
  EXPECT_FALSE(r.toy.on);
  EXPECT_EQ(r.toy.label, "hi");
  // Absent sections leave the defaults (b's required key is required only where b is given).
  const Read none = ReadText("{}\n");
  EXPECT_TRUE(none.errors.empty());
  EXPECT_EQ(none.toy.speed, 0.5);
}

// Tests each problem the reader reports, located at the key with its message.
TEST(SchemaTest, RefusesEachBadValueAtItsKey) {
  ExpectOne(ReadText("a:\n  speed: 0\n"), "t.yaml:2", "a.speed", "must be > 0 and <= 2 m/s (got 0)");
  ExpectOne(ReadText("a:\n  sub:\n    angle_deg: 91\n"), "t.yaml:3", "a.sub.angle_deg", "must be >= 0 and <= 90 deg (got 91)");
  ExpectOne(ReadText("a:\n  count: 11\n"), "t.yaml:2", "a.count", "must be in [1, 10] (got 11)");
  ExpectOne(ReadText("a:\n  count: 1.5\n"), "t.yaml:2", "a.count", "expected an integer");
  ExpectOne(ReadText("a:\n  mode: warp\n"), "t.yaml:2", "a.mode", "unknown mode 'warp' (known: slow, fast)");
  ExpectOne(ReadText("b:\n  on: 3\n  label: x\n"), "t.yaml:2", "b.on", "expected true or false");
  ExpectOne(ReadText("a:\n  sped: 1\n"), "t.yaml:2", "a.sped", "unknown key (expected one of: mode, speed, sub, count)");
  ExpectOne(ReadText("a:\n  sub: 3\n"), "t.yaml:2", "a.sub", "mapping");
  ExpectOne(ReadText("b:\n  on: true\n"), "t.yaml:2", "b.label", "missing required field");
  ExpectOne(ReadText("b:\n  label: x\n  length_m: 1\n", {}, "physics"), "t.yaml:3", "b.length_m", "not here");
  // A --set is located as such.
  ExpectOne(ReadText("a: {speed: 1}\n", {"a.speed=3"}), "--set a.speed=3", "a.speed", "(got 3)");
  // Every problem at once, each in its place.
  EXPECT_EQ(ReadText("a:\n  speed: 0\n  count: 0\n  bogus: 1\n").errors.size(), 3u);
}

struct Length {
  double seconds = 10;
  std::string from = "default";
};

Schema<Length> LengthSchema() {
  Schema<Length> s;
  s.Custom({"e.ticks", KeyType::kInteger, "", {}, {}, "", {}, "in ticks"},
           [](const ConfigNode& n, Length& l) { l.seconds = static_cast<double>(n.AsInt()) / 2, l.from = "ticks"; });
  s.Custom({"e.seconds", KeyType::kNumber, "s", {}, {}, "", {}, "in seconds"},
           [](const ConfigNode& n, Length& l) { l.seconds = n.AsDouble(), l.from = "seconds"; })
      .Either("e.ticks", "set either e.ticks or e.seconds, not both");
  return s;
}

// Tests the pair of ways to give one value (Key::Either): both in the file is refused at the
// second; a --set of either replaces the file's other.
TEST(SchemaTest, EitherOfTwoWaysAndAnOverrideReplacesTheFilesOther) {
  auto read = [](const std::string& text, const std::vector<std::string>& sets) {
    std::vector<ConfigOverride> o;
    for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
    Length l;
    Diagnostics problems;
    LengthSchema().Read(ConfigNode::LoadString(text, "t.yaml", o), l, problems);
    return std::pair{l, problems.errors()};
  };
  const auto both = read("e: {ticks: 4, seconds: 3}\n", {});
  ASSERT_EQ(both.second.size(), 1u);
  EXPECT_EQ(both.second[0].field(), "e.seconds");
  const auto set_seconds = read("e: {ticks: 4}\n", {"e.seconds=3"});
  EXPECT_TRUE(set_seconds.second.empty());
  EXPECT_EQ(set_seconds.first.from, "seconds");
  const auto set_ticks = read("e: {seconds: 3}\n", {"e.ticks=8"});
  EXPECT_TRUE(set_ticks.second.empty());
  EXPECT_EQ(set_ticks.first.from, "ticks");
  EXPECT_EQ(set_ticks.first.seconds, 4);
}

// Tests the documentation made from the declarations: types with their ranges and choices,
// defaults from a default T (scaled back to the file's unit), and the Markdown table.
TEST(SchemaTest, DocumentsEachKeyFromItsDeclaration) {
  const std::vector<KeyDoc> docs = ToySchema().Docs();
  ASSERT_EQ(docs.size(), 7u);
  EXPECT_EQ(docs[0].name, "a.mode");
  EXPECT_EQ(docs[0].type, "one of slow, fast");
  EXPECT_EQ(docs[0].fallback, "slow");
  EXPECT_EQ(docs[1].type, "number in (0, 2]");
  EXPECT_EQ(docs[1].unit, "m/s");
  EXPECT_EQ(docs[1].fallback, "0.5");
  EXPECT_EQ(docs[2].fallback, FormatDouble(0.1 / (std::numbers::pi / 180)));
  EXPECT_EQ(docs[3].type, "integer in [1, 10]");
  EXPECT_EQ(docs[4].fallback, "true");
  EXPECT_EQ(docs[5].fallback, "required");
  EXPECT_EQ(docs[6].type, "number");
  EXPECT_EQ(docs[6].description, "the speed again (grid only)");
  Toy other;
  other.speed = 1.25;
  EXPECT_EQ(ToySchema().Docs(other, "p.")[1].name, "p.a.speed");
  EXPECT_EQ(ToySchema().Docs(other)[1].fallback, "1.25");
  const std::string md = KeyTableMarkdown({{"k", "one of a|b", "", "a", "x | y"}});
  EXPECT_NE(md.find("| `k` | one of a\\|b |  | a | x \\| y |"), std::string::npos) << md;
}

// Tests the interval's own words for messages and documentation.
TEST(SchemaTest, IntervalsSayWhatTheyAccept) {
  EXPECT_TRUE(Interval::ClosedOpen(0, 1).Contains(0));
  EXPECT_FALSE(Interval::ClosedOpen(0, 1).Contains(1));
  EXPECT_FALSE(Interval::OpenClosed(0, 1).Contains(0));
  EXPECT_EQ(Interval::ClosedOpen(0, 1).Requirement(), ">= 0 and < 1");
  EXPECT_EQ(Interval::AtLeast(2).Requirement(), ">= 2");
  EXPECT_EQ(Interval::Closed(1, 5).Requirement(true), "in [1, 5]");
  EXPECT_EQ(Interval::ClosedOpen(0, 1).Text(), "[0, 1)");
  EXPECT_EQ(Interval::AtLeast(0).Text(), ">= 0");
  EXPECT_EQ(Interval::Any().Text(), "");
}

}  // namespace
}  // namespace formica
