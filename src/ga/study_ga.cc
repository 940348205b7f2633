#include "ga/study_ga.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/config.h"
#include "core/error.h"
#include "ga/state_text.h"

namespace formica::ga {

StudyGa::StudyGa(const std::vector<ParameterSpec>& specs, const OptimizerSettings& settings)
    : specs_(specs), settings_(settings), rng_(DeriveSeed(settings.seed, StreamTag::kGa)) {
  FORMICA_THROW_UNLESS(settings.population >= 2, settings.population);
  // The first population: every gene from its initial distribution.
  population_.resize(static_cast<std::size_t>(settings.population));
  for (Genome& g : population_) {
    for (const ParameterSpec& s : specs_) g.values.push_back(s.initial.Sample(rng_));
  }
  // Genomes given to start from take the first places (their draws are made and dropped).
  FORMICA_THROW_UNLESS(settings.initial.size() <= population_.size(), settings.initial.size(), population_.size());
  for (std::size_t i = 0; i < settings.initial.size(); ++i) {
    FORMICA_THROW_UNLESS(settings.initial[i].values.size() == specs_.size(), i, settings.initial[i].values.size());
    population_[i] = settings.initial[i];
  }
}

std::size_t StudyGa::Tournament(const std::vector<double>& fitness) {
  const std::uint64_t n = fitness.size();
  const std::size_t a = static_cast<std::size_t>(rng_.UniformInt(n));
  std::size_t b = static_cast<std::size_t>(rng_.UniformInt(n - 1));
  if (b >= a) ++b;  // two distinct teams
  return TournamentWinner(a, b, fitness);
}

Genome StudyGa::Breed(const Genome& parent1, const Genome& parent2) {
  Genome child;
  child.values.resize(parent1.values.size());
  for (std::size_t j = 0; j < child.values.size(); ++j) {
    // Independent assortment, then relative mutation (a gene at 0 stays 0).
    double v = rng_.Bernoulli(settings_.crossover_rate) ? parent2.values[j] : parent1.values[j];
    if (rng_.Bernoulli(settings_.mutation_rate)) v += rng_.Normal(0.0, settings_.mutation_sd * std::fabs(v));
    child.values[j] = v;
  }
  return child;
}

void StudyGa::Tell(const std::vector<double>& fitness) {
  FORMICA_THROW_UNLESS(fitness.size() == population_.size(), fitness.size(), population_.size());
  std::vector<Genome> next;
  next.reserve(population_.size());
  for (std::size_t i = 0; i < population_.size(); ++i) {
    const std::size_t p1 = Tournament(fitness);
    const std::size_t p2 = Tournament(fitness);
    next.push_back(Breed(population_[p1], population_[p2]));
  }
  population_ = std::move(next);
}

std::string StudyGa::SaveState() const {
  std::ostringstream os;
  os << "rng " << rng_.SaveState() << "\n";
  os << "population " << population_.size() << " " << specs_.size() << "\n";
  internal::WriteRows(os, population_);
  return os.str();
}

void StudyGa::LoadState(const std::string& state) {
  std::istringstream is(state);
  std::string word, rng_text;
  if (!(is >> word) || word != "rng" || !std::getline(is, rng_text)) {
    throw std::runtime_error("GA state: missing random generator");
  }
  Rng rng;
  rng.LoadState(rng_text);
  std::size_t n = 0, genes = 0;
  if (!(is >> word >> n >> genes) || word != "population" || n != population_.size() || genes != specs_.size()) {
    throw std::runtime_error("GA state: population does not match (" + std::to_string(n) + " x " +
                             std::to_string(genes) + ")");
  }
  std::vector<Genome> pop = internal::ReadRows(is, n, genes, "GA");
  rng_ = rng;
  population_ = std::move(pop);
}

}  // namespace formica::ga
