#include "core/params.h"

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/registry.h"
#include "cpfa/cpfa_controller.h"

namespace formica {
namespace {

const std::vector<ParameterSpec>& Specs() { return cpfa::CpfaParams::Specs(); }

std::string Full(const std::string& replace_line = "") {
  std::string s;
  for (const ParameterSpec& p : Specs()) {
    if (!replace_line.empty() && replace_line.rfind(p.name + ":", 0) == 0) s += replace_line + "\n";
    else s += p.name + ": 0.5\n";
  }
  return s;
}

// Tests that a parameter file of the nine names reads in declaration order.
TEST(ParamsTest, ReadsAllNine) {
  const Genome g = ReadGenome(ConfigNode::LoadString(Full("site_fidelity_rate: 2.5"), "p.yaml"),
                              Specs(), "formica.cpfa");
  ASSERT_EQ(g.values.size(), 9u);
  EXPECT_DOUBLE_EQ(g.values[7], 2.5);
  EXPECT_DOUBLE_EQ(cpfa::CpfaParams::FromGenome(g).site_fidelity_rate, 2.5);
}

// Tests that values above a probability's nominal range are accepted (they act as 1).
TEST(ParamsTest, AcceptsAnyFiniteNonNegative) {
  EXPECT_NO_THROW(ReadGenome(ConfigNode::LoadString(Full("travel_give_up: 3.5"), "p"), Specs(), "formica.cpfa"));
}

// Tests the refusals: negative, NaN, infinite, missing, unknown, wrong controller.
TEST(ParamsTest, RefusesBadGenomes) {
  auto fails = [](const std::string& yaml, const std::string& field) {
    try {
      ReadGenome(ConfigNode::LoadString(yaml, "p.yaml"), Specs(), "formica.cpfa");
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.location().rfind("p.yaml", 0), 0u);
    }
  };
  fails(Full("search_give_up: -0.1"), "search_give_up");
  fails(Full("search_give_up: .nan"), "search_give_up");
  fails(Full("search_give_up: .inf"), "search_give_up");
  fails(Full("search_give_up: lots"), "search_give_up");
  std::string missing = Full();
  missing.erase(missing.find("search_give_up"), std::string("search_give_up: 0.5\n").size());
  fails(missing, "search_give_up");
  fails(Full() + "search_giveup: 1\n", "search_giveup");
  fails("controller: formica.random_walk\n" + Full(), "controller");
}

// Tests that a parameter file's every problem is reported, each at its line.
TEST(ParamsTest, EveryProblemIsReported) {
  std::string text = Full("search_give_up: -1") + "bogus: 1\nother: 2\n";
  text.erase(text.find("travel_give_up"), std::string("travel_give_up: 0.5\n").size());
  try {
    ReadGenome(ConfigNode::LoadString(text, "p.yaml"), Specs(), "formica.cpfa");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    std::vector<std::string> fields;
    for (const ConfigError& p : e.problems()) fields.push_back(p.field());
    EXPECT_EQ(fields, (std::vector<std::string>{"bogus", "other", "travel_give_up", "search_give_up"})) << e.what();
  }
}

// Tests that a file for another controller is refused as that, not key by key: by its
// `controller:` key, or (given the registry) by keys that are all the other's parameters.
TEST(ParamsTest, AnotherControllersParametersAreNamedAsSuch) {
  const Registry registry = BuiltinRegistry();
  const std::string walk = "search_give_up: 0.002\nturn_sigma: 0.3\n";
  for (const std::string& text : {"controller: formica.random_walk\n" + walk, walk}) {
    try {
      ReadGenome(ConfigNode::LoadString(text, "p.yaml"), Specs(), "formica.cpfa", &registry);
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.problems().size(), 1u) << e.what();
      EXPECT_NE(std::string(e.what()).find("controller 'formica.random_walk'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("the world uses 'formica.cpfa'"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
    }
  }
  // A CPFA file with a typo stays a CPFA file with an unknown key.
  try {
    ReadGenome(ConfigNode::LoadString(Full() + "turn_sigma: 1\n", "p.yaml"), Specs(), "formica.cpfa", &registry);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "turn_sigma") << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  }
}

// Tests that a file whose `controller:` key names another controller is refused at that
// key's line naming both controllers and the world's file, and says when the one it
// names is not registered (a plug-in not loaded) (issue 19).
TEST(ParamsTest, AnotherControllersFileNamesTheWorldFile) {
  const Registry registry = BuiltinRegistry();
  try {
    ReadGenome(ConfigNode::LoadString("# walk\ncontroller: formica.random_walk\nturn_sigma: 1\n", "p.yaml"), Specs(),
               "formica.cpfa", &registry, "worlds/w.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), "p.yaml:2") << e.what();
    EXPECT_EQ(e.field(), "controller") << e.what();
    EXPECT_EQ(e.message(), "parameters are for controller 'formica.random_walk', the world uses 'formica.cpfa' (worlds/w.yaml)");
  }
  try {
    ReadGenome(ConfigNode::LoadString("controller: my.spiral\ngap: 1\n", "p.yaml"), Specs(), "formica.cpfa", &registry,
               "w.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no controller 'my.spiral' is registered"), std::string::npos) << e.what();
  }
}

// Tests ValidateGenome's refusals of in-memory genomes (GA and API use).
TEST(ParamsTest, ValidateGenome) {
  Genome g{std::vector<double>(9, 0.5)};
  EXPECT_NO_THROW(ValidateGenome(Specs(), g));
  g.values[3] = -1;
  EXPECT_THROW(ValidateGenome(Specs(), g), std::invalid_argument);
  g.values[3] = std::nan("");
  EXPECT_THROW(ValidateGenome(Specs(), g), std::invalid_argument);
  EXPECT_THROW(ValidateGenome(Specs(), Genome{{1.0}}), std::invalid_argument);
}

// Tests that a written parameter file reads back to the same bits.
TEST(ParamsTest, YamlRoundTrip) {
  Genome g;
  for (int i = 0; i < 9; ++i) g.values.push_back(0.1 * i + 1.0 / 3.0);
  const std::string text = GenomeToYaml(Specs(), g, "formica.cpfa", "evolved\nby test");
  EXPECT_EQ(ReadGenome(ConfigNode::LoadString(text, "p"), Specs(), "formica.cpfa"), g);
  EXPECT_NE(text.find("# evolved"), std::string::npos);
}

// Tests that initial distributions draw within their support with the right mean
// (5 standard errors over 100,000 draws).
TEST(ParamsTest, InitialDistributions) {
  Rng r(1);
  const int n = 100000;
  double su = 0, se = 0;
  for (int i = 0; i < n; ++i) {
    const double u = InitialDistribution::Uniform(0, 4).Sample(r);
    ASSERT_GE(u, 0);
    ASSERT_LT(u, 4);
    su += u;
    se += InitialDistribution::Exponential(10).Sample(r);
  }
  EXPECT_NEAR(su / n, 2.0, 5 * (4 / std::sqrt(12.0)) / std::sqrt(double(n)));
  EXPECT_NEAR(se / n, 0.1, 5 * 0.1 / std::sqrt(double(n)));
}

}  // namespace
}  // namespace formica
