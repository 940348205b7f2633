#include "core/diagnostics.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace formica {
namespace {

// Tests that a ConfigErrors is caught as a ConfigError, lists every problem one per
// line, keeps them accessible and is located at the first.
TEST(DiagnosticsTest, ConfigErrorsIsAConfigError) {
  const std::vector<ConfigError> list{{"a.yaml:1", "x", "bad x"}, {"a.yaml:2", "y", "bad y"}};
  try {
    throw ConfigErrors(list);
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "a.yaml:1: x: bad x\na.yaml:2: y: bad y");
    EXPECT_EQ(e.location(), "a.yaml:1");
    EXPECT_EQ(e.field(), "x");
    ASSERT_EQ(e.problems().size(), 2u);
    EXPECT_EQ(e.problems()[1].location(), "a.yaml:2");
    ASSERT_NE(dynamic_cast<const ConfigErrors*>(&e), nullptr);
    EXPECT_EQ(dynamic_cast<const ConfigErrors&>(e).errors().size(), 2u);
  }
  const ConfigError one("b.yaml:3", "z", "bad z");
  ASSERT_EQ(one.problems().size(), 1u);
  EXPECT_STREQ(one.problems()[0].what(), "b.yaml:3: z: bad z");
}

// Tests that the collector keeps what each check throws (a ConfigErrors flattened),
// lets other exceptions through, and throws one problem as itself and several as a list.
TEST(DiagnosticsTest, CollectsEveryProblemAndThrowsThemTogether) {
  Diagnostics d;
  EXPECT_NO_THROW(d.ThrowIfAny());
  EXPECT_TRUE(d.Try([] {}));
  EXPECT_FALSE(d.Try([] { throw ConfigError("f:1", "a", "first"); }));
  try {
    d.ThrowIfAny();
    FAIL() << "no error";
  } catch (const ConfigErrors&) {
    FAIL() << "one problem should be thrown as itself";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "f:1: a: first");
  }
  d.Try([] { throw ConfigErrors({{"f:2", "b", "second"}, {"f:3", "c", "third"}}); });
  d.Add("f:4", "d", "fourth");
  d.Add(ConfigError("f:5", "e", "fifth"));
  EXPECT_THROW(d.Try([] { throw std::logic_error("a bug, not input"); }), std::logic_error);
  ASSERT_EQ(d.size(), 5u);
  try {
    d.ThrowIfAny();
    FAIL() << "no error";
  } catch (const ConfigErrors& e) {
    ASSERT_EQ(e.errors().size(), 5u);
    EXPECT_EQ(e.errors()[2].location(), "f:3");
    EXPECT_STREQ(e.what(), "f:1: a: first\nf:2: b: second\nf:3: c: third\nf:4: d: fourth\nf:5: e: fifth");
  }
}

}  // namespace
}  // namespace formica
