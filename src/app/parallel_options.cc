#include "app/commands.h"

#include <charconv>
#include <limits>

namespace formica::app {

void AddParallelOptions(CLI::App& app, int& threads, bool& mpi) {
  CLI::Option* t = app.add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
  app.add_flag("--mpi", mpi, "evaluate across the ranks of an MPI job: mpirun -np N formica ... --mpi")->excludes(t);
}

void AddFailureOption(CLI::App& app, double& max_failed) {
  app.add_option("--max-failed", max_failed,
                 "largest share of a batch of evaluations that may fail (default 0: any failure ends the command, "
                 "exit code 1); failed evaluations are counted, reported and never scored")
      ->check(CLI::Range(0.0, 1.0));
}

void RefuseWhereInapplicable(CLI::App& app, std::vector<ApplicableWhen> rules) {
  app.callback([&app, rules = std::move(rules)] {
    for (const ApplicableWhen& r : rules) {
      if (app.count(r.option) > 0 && !r.applies()) throw CLI::ValidationError(r.option, "does not apply: " + r.why);
    }
  });
}

CLI::Option* AddSeedOption(CLI::App& app, std::uint64_t& seed, const std::string& help) {
  const CLI::Validator whole_number(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end) {
          return "must be a whole number in [0, " + std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                 "] (got '" + text + "')";
        }
        return "";
      },
      "UINT64");
  return app.add_option("--seed", seed, help)->check(whole_number);
}

}  // namespace formica::app
