#pragma once
/// @file
/// Text rows of numbers for optimiser states (internal): one genome per line,
/// shortest round-trip formatting, so a state reads back to the same bits.

#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/params.h"

namespace formica::ga::internal {

/// Writes each genome's values on one line, separated by spaces.
inline void WriteRows(std::ostream& os, const std::vector<Genome>& rows) {
  for (const Genome& g : rows) {
    for (std::size_t j = 0; j < g.values.size(); ++j) os << (j ? " " : "") << FormatDouble(g.values[j]);
    os << "\n";
  }
}

/// Reads `n` rows of `width` numbers; throws std::runtime_error naming `who` if they are not there.
/// Rows are allocated as they are read, so a corrupt count ends at the text's end, not in bad_alloc.
inline std::vector<Genome> ReadRows(std::istream& is, std::size_t n, std::size_t width, const std::string& who) {
  std::vector<Genome> rows;
  for (std::size_t i = 0; i < n; ++i) {
    Genome& g = rows.emplace_back();
    for (std::size_t j = 0; j < width; ++j) {
      double& v = g.values.emplace_back();
      std::string t;
      if (!(is >> t)) throw std::runtime_error(who + " state: truncated");
      const auto parsed = ParseDouble(t);
      if (!parsed) throw std::runtime_error(who + " state: bad number '" + t + "'");
      v = *parsed;
    }
  }
  return rows;
}

}  // namespace formica::ga::internal
