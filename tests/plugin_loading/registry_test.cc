// The Registry's refusals and origins (issue 19): ids registered twice, invalid
// parameter declarations, all-or-nothing merges, and a world's plugins: entries.
#include <limits>

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/plugin_loader.h"
#include "core/registry.h"
#include "core/world_spec.h"

namespace formica {
namespace {

// A controller with the given parameters (and no behaviour: never run here).
class Declared final : public ControllerPlugin {
 public:
  Declared(std::string id, std::vector<ParameterSpec> specs) : id_(std::move(id)), specs_(std::move(specs)) {}
  std::string id() const override { return id_; }
  std::string description() const override { return "declarations only"; }
  const std::vector<ParameterSpec>& parameters() const override { return specs_; }
  std::unique_ptr<TeamController> MakeTeam(const Genome&, const TeamContext&) const override { return nullptr; }

 private:
  std::string id_;
  std::vector<ParameterSpec> specs_;
};

ParameterSpec Param(const std::string& name, InitialDistribution d = InitialDistribution::Uniform(0, 1)) {
  return {name, "s", "", "", d};
}

// The message of the ConfigError `f` throws ("" if none).
template <typename F>
std::string Refusal(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Tests that an id registered again is refused naming it and where the first came
// from, and that every entry keeps its origin.
TEST(RegistryTest, DuplicateIdsAreRefusedNamingTheFirst) {
  Registry r = BuiltinRegistry();
  EXPECT_EQ(r.Origin(r.FindController("formica.cpfa")), "built-in");
  EXPECT_EQ(r.Origin(r.FindEngine("grid")), "built-in");
  EXPECT_EQ(r.Origin(r.FindLayout("power_law")), "built-in");
  r.set_origin("/p/liba.so");
  r.Add(std::make_unique<Declared>("a.one", std::vector<ParameterSpec>{Param("x")}));
  EXPECT_EQ(r.Origin(r.FindController("a.one")), "/p/liba.so");
  r.set_origin("/p/libb.so");
  EXPECT_EQ(Refusal([&] { r.Add(std::make_unique<Declared>("a.one", std::vector<ParameterSpec>{})); }),
            "/p/libb.so: controller id 'a.one' is already registered (by /p/liba.so)");
  EXPECT_EQ(Refusal([&] { r.Add(std::make_unique<Declared>("formica.cpfa", std::vector<ParameterSpec>{})); }),
            "/p/libb.so: controller id 'formica.cpfa' is already registered (by built-in)");
  EXPECT_NE(Refusal([&] { r.Add(std::make_unique<Declared>("", std::vector<ParameterSpec>{})); }).find("empty id"),
            std::string::npos);
}

// Tests that each kind of invalid parameter declaration is refused at Add, naming
// the controller, the parameter and why; valid ones (the built-ins') pass.
TEST(RegistryTest, InvalidParameterDeclarationsAreRefused) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::vector<ParameterSpec> specs;
    std::string why;
  };
  const std::vector<Case> cases = {
      {{Param("x"), Param("")}, "parameter 2: empty name"},
      {{Param("x"), Param("x")}, "parameter 2 'x': declared twice"},
      {{Param("x", InitialDistribution::Uniform(0, inf))}, "parameter 1 'x': initial range U(0, "},
      {{Param("x", InitialDistribution::Uniform(nan, 1))}, "is not finite"},
      {{Param("x", InitialDistribution::Uniform(2, 1))}, "parameter 1 'x': initial range U(2, 1) is inverted"},
      {{Param("x", InitialDistribution::Uniform(-1, 1))}, "reaches below 0"},
      {{Param("x", InitialDistribution::Exponential(0))}, "initial exponential rate 0 is not a finite positive number"},
      {{Param("x", InitialDistribution::Exponential(-2))}, "rate -2 is not"},
  };
  for (const Case& c : cases) {
    Registry r;
    const std::string msg = Refusal([&] { r.Add(std::make_unique<Declared>("t.c", c.specs)); });
    EXPECT_NE(msg.find("built-in: controller 't.c': invalid parameter declarations: "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.why), std::string::npos) << msg;
    EXPECT_EQ(r.FindController("t.c"), nullptr);
  }
  const Registry builtins = BuiltinRegistry();
  for (const auto& c : builtins.controllers()) EXPECT_EQ(ParameterDeclarationProblem(c->parameters()), "");
}

// Tests that ids and parameter names that would break the YAML and CSV formica writes
// (a comma, a colon, a hash, a quote, a space, a line break) are refused at Add, for every
// such character (issue 33, class 13).
TEST(RegistryTest, NamesThatBreakTheFilesAreRefused) {
  for (const std::string bad : {",", ":", "#", "\"", "'", " ", "\n", "{", "["}) {
    SCOPED_TRACE(bad);
    Registry r;
    const std::string id = Refusal([&] { r.Add(std::make_unique<Declared>("t" + bad + "c", std::vector<ParameterSpec>{Param("x")})); });
    EXPECT_NE(id.find("only letters, digits, '_', '.' and '-' may be used"), std::string::npos) << id;
    const std::string name = Refusal([&] { r.Add(std::make_unique<Declared>("t.c", std::vector<ParameterSpec>{Param("x" + bad + "y")})); });
    EXPECT_NE(name.find("only letters, digits and '_' may be used in a name"), std::string::npos) << name;
    EXPECT_EQ(r.FindController("t.c"), nullptr);
  }
  Registry r;
  r.Add(std::make_unique<Declared>("my-lab.levy_walk2", std::vector<ParameterSpec>{Param("step_2")}));
  EXPECT_NE(r.FindController("my-lab.levy_walk2"), nullptr);
}

// Tests that a merge with an id already present adds nothing at all.
TEST(RegistryTest, MergeIsAllOrNothing) {
  Registry r = BuiltinRegistry();
  Registry staged;
  staged.set_origin("/p/libc.so");
  staged.Add(std::make_unique<Declared>("c.new", std::vector<ParameterSpec>{}));
  staged.Add(std::make_unique<Declared>("formica.random_walk", std::vector<ParameterSpec>{}));
  const std::size_t before = r.controllers().size();
  EXPECT_EQ(Refusal([&] { r.Merge(std::move(staged)); }),
            "/p/libc.so: controller id 'formica.random_walk' is already registered (by built-in)");
  EXPECT_EQ(r.controllers().size(), before);
  EXPECT_EQ(r.FindController("c.new"), nullptr);
}

// Tests that a world naming a plug-in that is not loaded is refused at the
// entry's line (what a program reading worlds itself sees), and any other
// `plugins:` than a list too.
TEST(RegistryTest, WorldPluginEntryMustBeLoaded) {
  const Registry r = BuiltinRegistry();
  const std::string world = "engine: grid\nplugins:\n  - libx.so\n";
  const std::string msg = Refusal([&] { ReadWorldSpec(ConfigNode::LoadString(world, "/w/world.yaml"), r); });
  EXPECT_NE(msg.find("/w/world.yaml:3: plugins"), std::string::npos) << msg;
  EXPECT_NE(msg.find("plug-in /w/libx.so is not loaded"), std::string::npos) << msg;
  const std::string scalar =
      Refusal([&] { ReadWorldSpec(ConfigNode::LoadString("engine: grid\nplugins: libx.so\n", "w.yaml"), r); });
  EXPECT_NE(scalar.find("w.yaml:2: plugins: expected a list"), std::string::npos) << scalar;
}

}  // namespace
}  // namespace formica
