#include "core/params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace formica {

std::string InitialDistribution::ToString() const {
  if (kind == Kind::kUniform) return "U(" + FormatDouble(a) + ", " + FormatDouble(b) + ")";
  return "Exp(rate " + FormatDouble(a) + ")";
}

void ValidateGenome(const std::vector<ParameterSpec>& specs, const Genome& genome) {
  if (genome.values.size() != specs.size()) {
    throw std::invalid_argument("genome has " + std::to_string(genome.values.size()) +
                                " values, the controller declares " +
                                std::to_string(specs.size()));
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const double v = genome.values[i];
    if (!std::isfinite(v) || v < 0) {
      throw std::invalid_argument(specs[i].name + ": must be finite and >= 0 (got " +
                                  FormatDouble(v) + ")");
    }
  }
}

Genome ReadGenome(const ConfigNode& root, const std::vector<ParameterSpec>& specs,
                  const std::string& controller_id) {
  std::vector<std::string> allowed{"controller"};
  for (const ParameterSpec& s : specs) allowed.push_back(s.name);
  root.ExpectKeys(allowed);
  if (auto c = root.Find("controller"); c && c->AsString() != controller_id) {
    c->Fail("parameters are for controller '" + c->AsString() + "', the world uses '" +
            controller_id + "'");
  }
  Genome g;
  for (const ParameterSpec& s : specs) {
    const ConfigNode n = root.Child(s.name);
    const double v = n.AsDouble();
    if (v < 0) n.Fail("must be >= 0 (got " + FormatDouble(v) + ")");
    g.values.push_back(v);
  }
  return g;
}

Genome LoadGenomeFile(const std::string& path, const std::vector<ParameterSpec>& specs,
                      const std::string& controller_id) {
  return ReadGenome(ConfigNode::LoadFile(path), specs, controller_id);
}

std::string GenomeToYaml(const std::vector<ParameterSpec>& specs, const Genome& genome,
                         const std::string& controller_id, const std::string& header) {
  std::ostringstream os;
  if (!header.empty()) {
    std::istringstream hs(header);
    for (std::string line; std::getline(hs, line);) os << "# " << line << "\n";
  }
  os << "controller: " << controller_id << "\n";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    os << specs[i].name << ": " << FormatDouble(genome.values[i]) << "  # " << specs[i].symbol
       << ", " << specs[i].unit << "\n";
  }
  return os.str();
}

}  // namespace formica
