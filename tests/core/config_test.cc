#include "core/config.h"

#include <gtest/gtest.h>

namespace formica {
namespace {

// Tests that a field's error names the file, the 1-based line and the dotted path.
TEST(ConfigTest, ErrorNamesFileLineAndField) {
  const ConfigNode root = ConfigNode::LoadString("a: 1\nerrors:\n  rate: oops\n", "w.yaml");
  try {
    root.Child("errors").Child("rate").AsDouble();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), "w.yaml:3");
    EXPECT_EQ(e.field(), "errors.rate");
    EXPECT_STREQ(e.what(), "w.yaml:3: errors.rate: expected a number, got 'oops'");
  }
}

// Tests that unknown keys are errors naming the key and what was expected.
TEST(ConfigTest, UnknownKeyIsAnError) {
  const ConfigNode root = ConfigNode::LoadString("good: 1\nbda: 2\n", "w.yaml");
  try {
    root.ExpectKeys({"good", "bad"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), "w.yaml:2");
    EXPECT_EQ(e.field(), "bda");
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
  }
}

// Tests that malformed YAML reports the file and line of the syntax error.
TEST(ConfigTest, MalformedYamlNamesLine) {
  try {
    ConfigNode::LoadString("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location().rfind("bad.yaml:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos);
  }
}

// Tests that NaN and infinities are refused as numbers in every spelling.
TEST(ConfigTest, NonFiniteNumbersRefused) {
  for (const char* v : {".nan", "nan", ".inf", "-.inf", "inf"}) {
    const ConfigNode root = ConfigNode::LoadString(std::string("x: ") + v, "f.yaml");
    EXPECT_THROW(root.Child("x").AsDouble(), ConfigError) << v;
  }
  EXPECT_DOUBLE_EQ(ConfigNode::LoadString("x: 1e-3", "f").Child("x").AsDouble(), 1e-3);
}

// Tests that integers refuse fractions and that a missing file is a ConfigError.
TEST(ConfigTest, IntegersAndMissingFile) {
  EXPECT_THROW(ConfigNode::LoadString("n: 4.5", "f").Child("n").AsInt(), ConfigError);
  EXPECT_EQ(ConfigNode::LoadString("n: 6", "f").Child("n").AsInt(), 6);
  EXPECT_THROW(ConfigNode::LoadFile("/nonexistent/world.yaml"), ConfigError);
}

// Tests that --set overrides replace or add keys and that errors in them name the override.
TEST(ConfigTest, OverridesApplyAndAreNamedInErrors) {
  const ConfigNode root = ConfigNode::LoadString(
      "errors:\n  rate: 0.1\n", "w.yaml",
      {ConfigOverride::Parse("errors.rate=0.4"), ConfigOverride::Parse("new.key=bad")});
  EXPECT_DOUBLE_EQ(root.Child("errors").Child("rate").AsDouble(), 0.4);
  try {
    root.Child("new").Child("key").AsDouble();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), "--set new.key=bad");
  }
  EXPECT_THROW(ConfigOverride::Parse("novalue"), ConfigError);
  EXPECT_THROW(ConfigOverride::Parse("a..b=1"), ConfigError);
}

// Tests that FormatDouble round-trips exactly.
TEST(ConfigTest, FormatDoubleRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 12345.678901234567, 0.0}) {
    EXPECT_EQ(std::stod(FormatDouble(v)), v);
  }
}

}  // namespace
}  // namespace formica
