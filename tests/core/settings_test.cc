// Fixed controller settings: declarations, the world's robots.settings mapping,
// defaults and overrides, and each kind of error (issue 19).
#include "core/settings.h"

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/world_spec.h"
#include "tests/test_worlds.h"

namespace formica {
namespace {

std::vector<SettingSpec> Specs() {
  return {
      {"gap_cells", "number", "cells", "2.5", "distance between two spiral arms", 0.5, 10},
      {"arms", "integer", "", "4", "arms of the spiral", 1, 100},
      {"clockwise", "boolean", "", "false", "turn clockwise"},
      {"label", "string", "", "spiral", "a name"},
      {"team_size_hint", "integer", "robots", "required", "a required one", 1, 1000},
  };
}

// A controller that declares Specs() (and one that declares none).
class SettingsPlugin final : public ControllerPlugin {
 public:
  SettingsPlugin(std::string id, std::vector<SettingSpec> specs) : id_(std::move(id)), specs_(std::move(specs)) {}
  std::string id() const override { return id_; }
  std::string description() const override { return "test controller with settings"; }
  const std::vector<ParameterSpec>& parameters() const override { return none_; }
  std::vector<SettingSpec> settings() const override { return specs_; }
  std::unique_ptr<TeamController> MakeTeam(const Genome&, const TeamContext&) const override { return nullptr; }

 private:
  std::string id_;
  std::vector<SettingSpec> specs_;
  std::vector<ParameterSpec> none_;
};

Registry& SettingsRegistry() {
  static Registry r = [] {
    Registry reg = BuiltinRegistry();
    reg.Add(std::make_unique<SettingsPlugin>("test.settings", Specs()));
    return reg;
  }();
  return r;
}

WorldSpec Read(const std::string& robots, const std::vector<std::string>& sets = {}) {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
  return ReadWorldSpec(ConfigNode::LoadString("engine: grid\nevaluation: {ticks: 10}\n" + robots, "w.yaml", o),
                       SettingsRegistry());
}

// The problems reading `robots` gives, as "location|field|message".
std::vector<std::string> Problems(const std::string& robots, const std::vector<std::string>& sets = {}) {
  std::vector<std::string> out;
  try {
    Read(robots, sets);
  } catch (const ConfigError& e) {
    for (const ConfigError& p : e.problems()) out.push_back(p.location() + "|" + p.field() + "|" + p.message());
  }
  return out;
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Tests that absent settings take their declared defaults and given ones override them.
TEST(SettingsTest, DefaultsAndOverrides) {
  const WorldSpec w = Read("robots:\n  controller: test.settings\n  settings:\n    team_size_hint: 6\n    arms: 7\n");
  EXPECT_EQ(w.settings.Number("gap_cells"), 2.5);
  EXPECT_EQ(w.settings.Integer("arms"), 7);
  EXPECT_FALSE(w.settings.Boolean("clockwise"));
  EXPECT_EQ(w.settings.String("label"), "spiral");
  EXPECT_EQ(w.settings.Integer("team_size_hint"), 6);
  EXPECT_EQ(w.settings.Names(), (std::vector<std::string>{"gap_cells", "arms", "clockwise", "label", "team_size_hint"}));
}

// Tests that --set robots.settings.NAME=VALUE works as for the world's own keys, even
// where the file has no settings mapping.
TEST(SettingsTest, SetOnTheCommandLine) {
  const WorldSpec w = Read("robots: {controller: test.settings}\n",
                           {"robots.settings.team_size_hint=3", "robots.settings.clockwise=true",
                            "robots.settings.gap_cells=0.75"});
  EXPECT_EQ(w.settings.Integer("team_size_hint"), 3);
  EXPECT_TRUE(w.settings.Boolean("clockwise"));
  EXPECT_EQ(w.settings.Number("gap_cells"), 0.75);
  const std::vector<std::string> bad = Problems("robots: {controller: test.settings}\n",
                                                {"robots.settings.team_size_hint=3", "robots.settings.arms=0"});
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_TRUE(Contains(bad[0], "--set robots.settings.arms=0|robots.settings.arms|must be in [1, 100]")) << bad[0];
}

// Tests that an undeclared key is an error at its line that lists the declared ones.
TEST(SettingsTest, UnknownKeyListsTheKnownOnes) {
  const std::vector<std::string> p =
      Problems("robots:\n  controller: test.settings\n  settings:\n    team_size_hint: 6\n    gap: 3\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(Contains(p[0], "w.yaml:7|robots.settings.gap|unknown key (expected one of: gap_cells, arms, "
                             "clockwise, label, team_size_hint)")) << p[0];
}

// Tests that a value of the wrong type is an error at its line naming the key.
TEST(SettingsTest, WrongType) {
  const std::vector<std::string> p = Problems(
      "robots:\n  controller: test.settings\n  settings:\n    team_size_hint: 2.5\n    clockwise: 3\n"
      "    gap_cells: wide\n    label: [a]\n");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_TRUE(Contains(p[0], "w.yaml:8|robots.settings.gap_cells|expected a number")) << p[0];
  EXPECT_TRUE(Contains(p[1], "w.yaml:7|robots.settings.clockwise|expected true or false")) << p[1];
  EXPECT_TRUE(Contains(p[2], "w.yaml:9|robots.settings.label|expected a string")) << p[2];
  EXPECT_TRUE(Contains(p[3], "w.yaml:6|robots.settings.team_size_hint|expected an integer")) << p[3];
}

// Tests that values outside [min, max] are errors naming the range, every one listed.
TEST(SettingsTest, OutOfRange) {
  const std::vector<std::string> p = Problems(
      "robots:\n  controller: test.settings\n  settings: {team_size_hint: 1001, gap_cells: 0.25, arms: 101}\n");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(Contains(p[0], "robots.settings.gap_cells|must be in [0.5, 10] (got 0.25)")) << p[0];
  EXPECT_TRUE(Contains(p[1], "robots.settings.arms|must be in [1, 100] (got 101)")) << p[1];
  EXPECT_TRUE(Contains(p[2], "robots.settings.team_size_hint|must be in [1, 1000] (got 1001)")) << p[2];
}

// Tests that a required setting left out is an error naming it, at the settings mapping
// or, without one, at robots:.
TEST(SettingsTest, MissingRequired) {
  std::vector<std::string> p = Problems("robots:\n  controller: test.settings\n  settings: {arms: 2}\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(Contains(p[0], "w.yaml:5|robots.settings.team_size_hint|missing required setting of controller "
                             "'test.settings'")) << p[0];
  p = Problems("robots:\n  controller: test.settings\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(Contains(p[0], "w.yaml:4|robots.settings.team_size_hint|missing required")) << p[0];
}

// Tests that a settings mapping for a controller that declares none is an error.
TEST(SettingsTest, MappingForAControllerWithoutSettings) {
  const std::vector<std::string> p = Problems("robots:\n  controller: formica.cpfa\n  settings: {gap_cells: 2}\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(Contains(p[0], "w.yaml:5|robots.settings|controller 'formica.cpfa' declares no settings")) << p[0];
  EXPECT_TRUE(testing::DefaultGridWorld().settings.Names().empty());
}

// Tests that every problem of the file is listed at once, world keys and settings together.
TEST(SettingsTest, AllProblemsListed) {
  const std::vector<std::string> p = Problems(
      "robots:\n  controller: test.settings\n  count: 0\n  settings: {arms: x, bogus: 1}\n");
  ASSERT_EQ(p.size(), 4u);  // count, bogus, arms, the missing team_size_hint
}

// Tests that reading a setting as another type than declared, or one never declared, is refused.
TEST(SettingsTest, AccessorsRefuseWrongTypeAndName) {
  Settings s;
  s.SetInteger("arms", 3);
  EXPECT_THROW(s.Number("arms"), std::invalid_argument);
  EXPECT_THROW(s.Integer("legs"), std::invalid_argument);
  EXPECT_EQ(s.Text("arms"), "3");
}

// Tests that bad declarations are found: empty, dotted or repeated names, unknown types,
// empty ranges, ranges on booleans, defaults that do not read or lie out of range.
TEST(SettingsTest, DeclarationProblems) {
  EXPECT_TRUE(SettingSpecProblems(Specs()).empty());
  const std::vector<SettingSpec> bad = {
      {"", "number", "", "1", ""},
      {"a.b", "number", "", "1", ""},
      {"x", "number", "", "1", ""},
      {"x", "number", "", "1", ""},
      {"t", "float", "", "1", ""},
      {"r", "number", "", "1", "", 2, 1},
      {"b", "boolean", "", "true", "", 0, 1},
      {"d", "integer", "", "1.5", ""},
      {"o", "number", "", "20", "", 0, 10},
  };
  const std::vector<std::string> p = SettingSpecProblems(bad);
  ASSERT_EQ(p.size(), 8u);
  EXPECT_TRUE(Contains(p[0], "name is empty"));
  EXPECT_TRUE(Contains(p[1], "contains a '.'"));
  EXPECT_TRUE(Contains(p[2], "declared twice"));
  EXPECT_TRUE(Contains(p[3], "unknown type 'float'"));
  EXPECT_TRUE(Contains(p[4], "range [2, 1]"));
  EXPECT_TRUE(Contains(p[5], "a boolean has no range"));
  EXPECT_TRUE(Contains(p[6], "default '1.5' is not a valid integer"));
  EXPECT_TRUE(Contains(p[7], "default '20' is not a valid number"));
}

// Tests the one-line description `formica plugins` prints.
TEST(SettingsTest, Description) {
  EXPECT_EQ(DescribeSetting(Specs()[0]),
            "gap_cells (number, cells; default 2.5; in [0.5, 10]): distance between two spiral arms");
  EXPECT_EQ(DescribeSetting(Specs()[2]), "clockwise (boolean; default false): turn clockwise");
}

}  // namespace
}  // namespace formica
