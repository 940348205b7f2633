#include "core/config.h"

#include <filesystem>
#include <fstream>
#include <functional>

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

// The problems a ConfigError stands for, as "location: field: message" lines.
std::vector<std::string> Problems(const std::function<void()>& f) {
  std::vector<std::string> out;
  try {
    f();
  } catch (const ConfigError& e) {
    for (const ConfigError& p : e.problems()) out.push_back(p.what());
  }
  return out;
}

// Tests that a key given twice in one mapping, at any depth, is an error at the second
// occurrence naming the first, and that every such key is reported.
TEST(ConfigTest, DuplicateKeysAreErrorsAtTheSecondOccurrence) {
  const std::vector<std::string> p = Problems([] {
    ConfigNode::LoadString("engine: grid\narena:\n  cells: 9\n  cells: 10\nlist:\n  - {a: 1, a: 2}\nengine: physics\n",
                           "w.yaml");
  });
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], "w.yaml:4: cells: duplicate key (first given at line 3)");
  EXPECT_EQ(p[1], "w.yaml:6: a: duplicate key (first given at line 6)");
  EXPECT_EQ(p[2], "w.yaml:7: engine: duplicate key (first given at line 1)");
  // The same key in different mappings, and an aliased mapping, are fine.
  EXPECT_NO_THROW(ConfigNode::LoadString("a: {x: 1}\nb: {x: 2}\nc: &m {y: 1}\nd: *m\ne: *m\n", "w.yaml"));
}

// Tests that nesting deeper than kMaxYamlDepth is refused as that, with the line,
// both below and above the YAML parser's own limit.
TEST(ConfigTest, DeepNestingIsRefusedNamingTheDepth) {
  for (int depth : {kMaxYamlDepth + 1, 600, 5000}) {
    const std::string text = "a: 1\nb: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
    const std::vector<std::string> p = Problems([&] { ConfigNode::LoadString(text, "deep.yaml"); });
    ASSERT_EQ(p.size(), 1u) << depth;
    EXPECT_EQ(p[0].rfind("deep.yaml:2: ", 0), 0u) << p[0];
    EXPECT_NE(p[0].find("nested more than " + std::to_string(kMaxYamlDepth) + " levels deep"), std::string::npos)
        << p[0];
  }
  const std::string ok = "b: " + std::string(kMaxYamlDepth, '[') + std::string(kMaxYamlDepth, ']') + "\n";
  EXPECT_NO_THROW(ConfigNode::LoadString(ok, "ok.yaml"));
}

// Tests that input files are read only when regular and at most kMaxInputFileBytes,
// each refusal naming the file.
TEST(ConfigTest, InputFilesAreCappedAndMustBeRegular) {
  const std::filesystem::path dir = std::filesystem::path(FORMICA_BINARY_DIR) / "test-out" / "config" / "input-files";
  std::filesystem::create_directories(dir);
  auto refused = [](const std::string& path, const std::string& words) {
    const std::vector<std::string> p = Problems([&] { ConfigNode::LoadFile(path); });
    ASSERT_EQ(p.size(), 1u) << path;
    EXPECT_EQ(p[0].rfind(path + ": ", 0), 0u) << p[0];
    EXPECT_NE(p[0].find(words), std::string::npos) << p[0];
  };
  refused(dir.string(), "is a directory, not a regular file");
  refused("/dev/zero", "is not a regular file");
  refused((dir / "missing.yaml").string(), "cannot read the file");
  const std::filesystem::path big = dir / "big.yaml";
  std::ofstream(big) << "a: 1\n";
  std::filesystem::resize_file(big, kMaxInputFileBytes + 1);
  refused(big.string(), "is larger than 16 MiB");
  std::filesystem::resize_file(big, kMaxInputFileBytes);
  EXPECT_EQ(ReadInputFile(big.string()).size(), kMaxInputFileBytes);
}

// Tests that an error in a key an override made names the override, not the file.
TEST(ConfigTest, ErrorsInKeysAnOverrideMadeNameIt) {
  const ConfigNode root = ConfigNode::LoadString("a: {b: 1}\n", "w.yaml",
                                                 {ConfigOverride::Parse("bogus.key=1"), ConfigOverride::Parse("a.c=2")});
  const std::vector<std::string> top = Problems([&] { root.ExpectKeys({"a"}); });
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0].rfind("--set bogus.key=1: bogus: unknown key", 0), 0u) << top[0];
  const std::vector<std::string> inner = Problems([&] { root.Child("a").ExpectKeys({"b"}); });
  ASSERT_EQ(inner.size(), 1u);
  EXPECT_EQ(inner[0].rfind("--set a.c=2: a.c: unknown key", 0), 0u) << inner[0];
  // A file's own key stays at its line.
  EXPECT_EQ(root.Child("a").Child("b").Location(), "w.yaml:1");
}

// Tests that ExpectKeys reports every unknown key, each at its line.
TEST(ConfigTest, EveryUnknownKeyIsReported) {
  const ConfigNode root = ConfigNode::LoadString("x: 1\ngood: 2\ny: 3\n", "w.yaml");
  const std::vector<std::string> p = Problems([&] { root.ExpectKeys({"good"}); });
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].rfind("w.yaml:1: x: unknown key", 0), 0u) << p[0];
  EXPECT_EQ(p[1].rfind("w.yaml:3: y: unknown key", 0), 0u) << p[1];
}

}  // namespace
}  // namespace formica
