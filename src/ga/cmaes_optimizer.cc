#include "ga/cmaes_optimizer.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>

#include "core/config.h"
#include "core/error.h"
#include "core/random.h"
#include "ga/state_text.h"

namespace formica::ga {

namespace {

// What the problem does when pagmo asks for a fitness: record the point (a
// sampling pass) or hand back the fitness formica measured (the replay pass).
struct Exchange {
  bool recording = true;
  std::vector<pagmo::vector_double> recorded;
  std::vector<pagmo::vector_double> expected;  // the points of the replayed generation
  std::vector<double> fitness;                 // their fitness, minimised (negated)
  std::size_t next = 0;
};

// The pagmo problem: box bounds and the exchange above. It computes nothing.
struct ExchangeProblem {
  std::shared_ptr<Exchange> exchange;
  pagmo::vector_double lb, ub;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    Exchange& e = *exchange;
    if (e.recording) {
      e.recorded.push_back(x);
      return {0.0};
    }
    FORMICA_THROW_UNLESS(e.next < e.fitness.size(), e.next, e.fitness.size());
    // The replay must see exactly the points that were evaluated.
    if (x != e.expected[e.next]) throw std::logic_error("CMA-ES replay drew a different sample");
    return {e.fitness[e.next++]};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lb, ub}; }
};

double UpperBound(const InitialDistribution& d) {
  if (d.kind == InitialDistribution::Kind::kUniform) return d.b;
  return -std::log(0.01) / d.a;  // 0.99 quantile of Exp(rate a)
}

}  // namespace

struct CmaesOptimizer::Impl {
  std::shared_ptr<Exchange> exchange = std::make_shared<Exchange>();
  ExchangeProblem udp;
  pagmo::algorithm algo;
  std::optional<pagmo::population> pop;  // the last evaluated generation, as pagmo sees it

  // Draws the next generation's samples on copies of the algorithm and population.
  std::vector<Genome> Sample() {
    pagmo::algorithm a = algo;
    pagmo::population p = *pop;
    exchange->recording = true;
    exchange->recorded.clear();
    a.evolve(p);
    std::vector<Genome> out;
    for (const auto& x : exchange->recorded) out.push_back(Genome{x});
    return out;
  }
};

CmaesOptimizer::CmaesOptimizer(const std::vector<ParameterSpec>& specs, const OptimizerSettings& settings)
    : specs_(specs), settings_(settings), impl_(std::make_unique<Impl>()) {
  FORMICA_THROW_UNLESS(settings.population >= 5, settings.population);  // pagmo's cmaes needs 5
  FORMICA_THROW_UNLESS(settings.cmaes_sigma0 > 0, settings.cmaes_sigma0);
  FORMICA_THROW_UNLESS(settings.initial.empty(), settings.initial.size());  // the GA's only
  for (const ParameterSpec& s : specs_) upper_.push_back(UpperBound(s.initial));
  impl_->udp = ExchangeProblem{impl_->exchange, pagmo::vector_double(specs_.size(), 0.0), upper_};
  // One generation per evolve(), state kept between calls, no early stops
  // (ftol = xtol = 0: a noisy fitness must not end the run), samples clipped to the box.
  const auto seed = static_cast<unsigned>(DeriveSeed(settings.seed, StreamTag::kGa) & 0xffffffffu);
  impl_->algo = pagmo::algorithm(pagmo::cmaes(1, -1, -1, -1, -1, settings.cmaes_sigma0, 0.0, 0.0,
                                              /*memory=*/true, /*force_bounds=*/true, seed));
  // The first population, as the GA's: each gene from its initial distribution.
  Rng rng(DeriveSeed(settings.seed, StreamTag::kGa));
  population_.resize(static_cast<std::size_t>(settings.population));
  for (Genome& g : population_) {
    for (std::size_t j = 0; j < specs_.size(); ++j) {
      g.values.push_back(std::min(specs_[j].initial.Sample(rng), upper_[j]));
    }
  }
}

CmaesOptimizer::~CmaesOptimizer() = default;

void CmaesOptimizer::Tell(const std::vector<double>& fitness) {
  FORMICA_THROW_UNLESS(fitness.size() == population_.size(), fitness.size(), population_.size());
  Impl& m = *impl_;
  if (!m.pop) {
    // The first generation becomes pagmo's starting population.
    m.pop.emplace(pagmo::problem(m.udp));
    for (std::size_t i = 0; i < population_.size(); ++i) m.pop->push_back(population_[i].values, {-fitness[i]});
  } else {
    // Replay: the real algorithm draws the same samples and gets their fitness.
    m.exchange->recording = false;
    m.exchange->expected.clear();
    for (const Genome& g : population_) m.exchange->expected.push_back(g.values);
    m.exchange->fitness.clear();
    for (double f : fitness) m.exchange->fitness.push_back(-f);
    m.exchange->next = 0;
    *m.pop = m.algo.evolve(*m.pop);
    FORMICA_THROW_UNLESS(m.exchange->next == fitness.size(), m.exchange->next, fitness.size());
  }
  population_ = m.Sample();
}

std::string CmaesOptimizer::SaveState() const {
  std::ostringstream os;
  {
    std::ostringstream algo;
    boost::archive::text_oarchive oa(algo);
    oa << impl_->algo;
    os << "algorithm " << algo.str().size() << "\n" << algo.str() << "\n";
  }
  const std::size_t evaluated = impl_->pop ? impl_->pop->size() : 0;
  os << "evaluated " << evaluated << "\n";
  std::vector<Genome> xf;  // each evaluated point with its (minimised) fitness last
  for (std::size_t i = 0; i < evaluated; ++i) {
    xf.push_back(Genome{impl_->pop->get_x()[i]});
    xf.back().values.push_back(impl_->pop->get_f()[i][0]);
  }
  internal::WriteRows(os, xf);
  os << "pending " << population_.size() << "\n";
  internal::WriteRows(os, population_);
  return os.str();
}

void CmaesOptimizer::LoadState(const std::string& state) {
  std::istringstream is(state);
  std::string word;
  std::size_t bytes = 0;
  if (!(is >> word >> bytes) || word != "algorithm") throw std::runtime_error("CMA-ES state: missing algorithm");
  is.get();
  if (bytes > state.size()) {
    throw std::runtime_error("CMA-ES state: algorithm claims " + std::to_string(bytes) + " bytes of a " +
                             std::to_string(state.size()) + "-byte state");
  }
  std::string algo_text(bytes, '\0');
  if (!is.read(algo_text.data(), static_cast<std::streamsize>(bytes))) throw std::runtime_error("CMA-ES state: truncated");
  pagmo::algorithm algo;
  try {
    std::istringstream as(algo_text);
    boost::archive::text_iarchive ia(as);
    ia >> algo;
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("CMA-ES state: unreadable algorithm: ") + e.what());
  }
  std::size_t evaluated = 0, pending = 0;
  if (!(is >> word >> evaluated) || word != "evaluated") throw std::runtime_error("CMA-ES state: missing population");
  if (evaluated > static_cast<std::size_t>(settings_.population)) {
    throw std::runtime_error("CMA-ES state: " + std::to_string(evaluated) + " evaluated points, more than the population " +
                             std::to_string(settings_.population));
  }
  std::optional<pagmo::population> pop;
  if (evaluated > 0) {
    pop.emplace(pagmo::problem(impl_->udp));
    for (Genome& row : internal::ReadRows(is, evaluated, specs_.size() + 1, "CMA-ES")) {
      const double f = row.values.back();
      row.values.pop_back();
      pop->push_back(row.values, {f});
    }
  }
  if (!(is >> word >> pending) || word != "pending" || pending != static_cast<std::size_t>(settings_.population)) {
    throw std::runtime_error("CMA-ES state: population size does not match");
  }
  std::vector<Genome> next = internal::ReadRows(is, pending, specs_.size(), "CMA-ES");
  impl_->algo = algo;
  impl_->pop = std::move(pop);
  population_ = std::move(next);
}

}  // namespace formica::ga
