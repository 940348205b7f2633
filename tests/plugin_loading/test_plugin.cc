// Tiny plug-ins for the loading tests, one MODULE library per variant (the
// compile definition FORMICA_TEST_PLUGIN_<VARIANT> picks it; tests/CMakeLists.txt):
//   GOOD             registers the controller test.straight (one parameter)
//   NO_ENTRY         a shared library without formica_plugin_entry
//   API_NEXT         states API version kPluginApiVersion + 1
//   DUPLICATE_ID     registers formica.cpfa again
//   THROWS           its registration throws
//   EMPTY_NAME, DUPLICATE_PARAM, NONFINITE_RANGE   invalid parameter declarations
//   BAD_SETTING      an invalid setting declaration (a default outside its range)
//   EVAL_THROWS      a controller that throws during an evaluation
//   CRASH            a controller that crashes (SIGSEGV) in its own code during an evaluation
//   CRASH_LIBC       a controller that makes the C library fault (memset on a null pointer)
//   CRASH_RAISE      a controller that raises SIGSEGV itself (no faulting instruction)
//   THROWS_INT       a controller that throws something not a std::exception (an int)
//   NULL_TEAM        a controller whose MakeTeam returns null
//   NAN_TARGET       a controller that sends its robots to (NaN, NaN)
//   NO_PARAMS        test.straight with no evolvable parameter (a fixed turn)
//   PRINTS           test.straight writing to stdout (printf and std::cout) when it registers,
//                    makes a team and searches
//   LOCALE           test.straight setting a global C++ locale that groups digits with '.'
//                    (as a plug-in setting the user's locale would) when it registers and
//                    makes a team
//   BAD_LAYOUT       also a layout "test.bad_layout" whose `fault:` key picks what it
//                    returns wrong: off (a cell off the lattice), twice (a cell twice),
//                    count (fewer cells than its resource_count)
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <locale>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/plugin_api.h"

namespace {
using namespace formica;

#if defined(FORMICA_TEST_PLUGIN_LOCALE)
struct Grouping;
void SetGroupingLocale();
#endif

#if defined(FORMICA_TEST_PLUGIN_EVAL_THROWS)
constexpr const char* kId = "test.eval_throws";
#elif defined(FORMICA_TEST_PLUGIN_THROWS_INT)
constexpr const char* kId = "test.throws_int";
#elif defined(FORMICA_TEST_PLUGIN_NULL_TEAM)
constexpr const char* kId = "test.null_team";
#elif defined(FORMICA_TEST_PLUGIN_NAN_TARGET)
constexpr const char* kId = "test.nan_target";
#elif defined(FORMICA_TEST_PLUGIN_CRASH) || defined(FORMICA_TEST_PLUGIN_CRASH_LIBC) || defined(FORMICA_TEST_PLUGIN_CRASH_RAISE)
constexpr const char* kId = "test.crash";
#elif defined(FORMICA_TEST_PLUGIN_DUPLICATE_ID)
constexpr const char* kId = "formica.cpfa";
#else
constexpr const char* kId = "test.straight";
#endif

// Walks out of the nest to the arena's edge and back, searching straight on
// after a turn of `turn_rad` per step; never gives up.
class StraightTeam final : public TeamController {
 public:
  StraightTeam(double turn, const TeamContext& c) : turn_(turn), arena_(c.arena) {}
  Trip Begin(int, const Observation&) override { return Out(); }
  bool GiveUpTravel(int, const Observation&) override { return false; }
  void Arrived(int, const Observation&) override {}
  SearchAction SearchStep(int, const Observation&) override {
#if defined(FORMICA_TEST_PLUGIN_EVAL_THROWS)
    throw std::runtime_error("the test controller's search step failed");
#elif defined(FORMICA_TEST_PLUGIN_CRASH)
    // A null pointer the compiler cannot see (an unset variable's value) written here.
    *reinterpret_cast<volatile int*>(std::getenv("FORMICA_TEST_NO_SUCH_VARIABLE")) = 1;
#elif defined(FORMICA_TEST_PLUGIN_CRASH_LIBC)
    {
      // Through a volatile pointer, so that the compiler cannot inline the call into this code.
      void* (*volatile set)(void*, int, std::size_t) = &std::memset;
      set(std::getenv("FORMICA_TEST_NO_SUCH_VARIABLE"), 0, 4096);
    }
#elif defined(FORMICA_TEST_PLUGIN_CRASH_RAISE)
    std::raise(SIGSEGV);
#elif defined(FORMICA_TEST_PLUGIN_THROWS_INT)
    throw 42;
#elif defined(FORMICA_TEST_PLUGIN_PRINTS)
    std::cout << "the plug-in's search step talks on stdout\n";
#endif
    SearchAction a;
    a.turn = true;
    a.turn_rad = turn_;
    return a;
  }
  void PickedUp(int, const Observation&, int) override {}
  Trip AtNest(int, const Observation&, const NestVisit&) override { return Out(); }
  // Metrics named as evaluations.csv's fixed columns, and with a comma.
  void AppendMetrics(Metrics& m) const override {
    m.push_back({"collected", 7});
    m.push_back({"failure", 8});
    m.push_back({"steps, turned", 9});
  }

 private:
  Trip Out() const {
#if defined(FORMICA_TEST_PLUGIN_NAN_TARGET)
    return Trip{TripKind::kUninformed, Vec2(std::nan(""), std::nan(""))};
#endif
    return Trip{TripKind::kUninformed, arena_.CellToWorld(Cell{arena_.nest.x + 3, arena_.nest.y})};
  }
  double turn_;
  ArenaGeometry arena_;
};

class Straight final : public ControllerPlugin {
 public:
  std::string id() const override { return kId; }
  std::string description() const override { return "a test controller: out, then straight on with a turn per step"; }
  const std::vector<ParameterSpec>& parameters() const override {
    static const std::vector<ParameterSpec> specs = [] {
      std::vector<ParameterSpec> s = {
          {"turn", "t", "rad per search step", "turn before each search step", InitialDistribution::Uniform(0, 1)}};
#if defined(FORMICA_TEST_PLUGIN_EMPTY_NAME)
      s.push_back({"", "e", "", "no name", InitialDistribution::Uniform(0, 1)});
#elif defined(FORMICA_TEST_PLUGIN_DUPLICATE_PARAM)
      s.push_back(s.front());
#elif defined(FORMICA_TEST_PLUGIN_NONFINITE_RANGE)
      s.push_back({"reach", "r", "m", "unbounded",
                   InitialDistribution::Uniform(0, std::numeric_limits<double>::infinity())});
#elif defined(FORMICA_TEST_PLUGIN_NO_PARAMS)
      s.clear();
#endif
      return s;
    }();
    return specs;
  }
#if defined(FORMICA_TEST_PLUGIN_BAD_SETTING)
  std::vector<SettingSpec> settings() const override {
    return {SettingSpec{"reach", "number", "m", "5", "a default outside its own range", 0, 1}};
  }
#endif
  std::unique_ptr<TeamController> MakeTeam(const Genome& genome, const TeamContext& context) const override {
#if defined(FORMICA_TEST_PLUGIN_NULL_TEAM)
    return nullptr;
#elif defined(FORMICA_TEST_PLUGIN_PRINTS)
    std::printf("the plug-in makes a team, on stdout\n");
#elif defined(FORMICA_TEST_PLUGIN_LOCALE)
    SetGroupingLocale();
#endif
    return std::make_unique<StraightTeam>(genome.values.empty() ? 0.3 : genome.values[0], context);
  }
};

#if defined(FORMICA_TEST_PLUGIN_BAD_LAYOUT)
// Ten resources in a row from the arena's corner, and one fault.
class BadLayout final : public LayoutGenerator {
 public:
  explicit BadLayout(std::string fault) : fault_(std::move(fault)) {}
  Layout Generate(const ArenaGeometry& arena, Rng&) const override {
    Layout l;
    for (int k = 0; k < 10; ++k) l.resources.push_back(Cell{k, 0});
    if (fault_ == "off") l.resources.back() = Cell{arena.cells + 5, 0};
    if (fault_ == "twice") l.resources.back() = Cell{0, 0};
    if (fault_ == "count") l.resources.pop_back();
    return l;
  }
  int resource_count() const override { return 10; }

 private:
  std::string fault_;
};

class BadLayoutPlugin final : public LayoutPlugin {
 public:
  std::string id() const override { return "test.bad_layout"; }
  std::string description() const override { return "a layout that returns what it must not"; }
  std::vector<KeyDoc> keys() const override { return {{"fault", "string", "", "required", "off, twice or count"}}; }
  std::shared_ptr<const LayoutGenerator> Configure(const ConfigNode& layout) const override {
    return std::make_shared<BadLayout>(layout.GetString("fault", "off"));
  }
};
#endif

#if defined(FORMICA_TEST_PLUGIN_LOCALE)
// Thousands grouped with '.', decimals with ',' (as de_DE), without needing the locale installed.
struct Grouping : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};
void SetGroupingLocale() { std::locale::global(std::locale(std::locale::classic(), new Grouping)); }
#endif

[[maybe_unused]] void Register(Registry& registry) {
#if defined(FORMICA_TEST_PLUGIN_PRINTS)
  std::printf("the plug-in registers, on stdout\n");
  std::fflush(stdout);
#elif defined(FORMICA_TEST_PLUGIN_LOCALE)
  SetGroupingLocale();
#endif
#if defined(FORMICA_TEST_PLUGIN_THROWS)
  throw std::runtime_error("the test plug-in refuses to register");
#endif
  registry.Add(std::make_unique<Straight>());
#if defined(FORMICA_TEST_PLUGIN_BAD_LAYOUT)
  registry.Add(std::make_unique<BadLayoutPlugin>());
#endif
}

}  // namespace

#if defined(FORMICA_TEST_PLUGIN_API_NEXT)
extern "C" __attribute__((visibility("default"))) const formica::PluginEntry* formica_plugin_entry() {
  static const formica::PluginEntry entry{formica::kPluginApiVersion + 1, "api_next", &Register};
  return &entry;
}
#elif defined(FORMICA_TEST_PLUGIN_NO_ENTRY)
extern "C" __attribute__((visibility("default"))) int formica_test_not_an_entry() { return 1; }
#else
FORMICA_PLUGIN("test", Register)
#endif
