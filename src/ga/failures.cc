#include "ga/failures.h"

#include "core/config.h"

namespace formica::ga {

namespace {

std::string First(const std::vector<EvaluationResult>& results, const FailureCount& c,
                  const std::function<std::string(std::size_t)>& label) {
  const std::string who = label ? label(c.first) : "evaluation " + std::to_string(c.first);
  const std::string& why = results[c.first].failure;
  return who + ": " + (why.empty() ? "(no reason given)" : why);
}

}  // namespace

FailureCount CountFailures(const std::vector<EvaluationResult>& results) {
  FailureCount c;
  c.total = static_cast<int>(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].ok) continue;
    if (c.failed++ == 0) c.first = i;
  }
  return c;
}

FailureCount ApplyFailurePolicy(const std::vector<EvaluationResult>& results, const FailurePolicy& policy,
                                const std::string& what, const std::function<std::string(std::size_t)>& label) {
  const FailureCount c = CountFailures(results);
  if (c.failed == 0) return c;
  const bool all = c.failed == c.total;
  if (all || c.failed > policy.max_failed * c.total) {
    throw EvaluationsFailed(what + ": " + std::to_string(c.failed) + " of " + std::to_string(c.total) +
                            " evaluations failed (" +
                            (all ? std::string("nothing left to score")
                                 : "more than --max-failed " + FormatDouble(policy.max_failed) + " allows") +
                            "); first: " + First(results, c, label));
  }
  return c;
}

std::string DescribeFailures(const std::vector<EvaluationResult>& results, const FailureCount& c,
                             const FailurePolicy& policy, const std::string& what,
                             const std::function<std::string(std::size_t)>& label) {
  if (c.failed == 0) return "";
  return what + ": " + std::to_string(c.failed) + " of " + std::to_string(c.total) +
         " evaluations failed (within --max-failed " + FormatDouble(policy.max_failed) + "); first: " +
         First(results, c, label);
}

FailureCount PoliceBatch(const std::vector<EvaluationResult>& results, const FailurePolicy& policy,
                         const std::string& what, const std::function<std::string(std::size_t)>& label,
                         std::ostream* warnings, const std::string& prefix) {
  const FailureCount c = ApplyFailurePolicy(results, policy, what, label);
  if (c.failed > 0 && warnings) *warnings << prefix << DescribeFailures(results, c, policy, what, label) << "\n";
  return c;
}

std::vector<EvaluationResult> PolicedEvaluator::EvaluateAll(const WorldSpec& world, const std::vector<Genome>& genomes,
                                                            const std::vector<EvaluationTask>& tasks) {
  std::vector<EvaluationResult> results = inner_.EvaluateAll(world, genomes, tasks);
  const std::string what = what_ + " " + std::to_string(++batches_);
  PoliceBatch(results, policy_, what, {}, warnings_);
  return results;
}

}  // namespace formica::ga
