#pragma once
/// @file
/// The distributed deterministic spiral search (DDSA; Fricke, Hecker, Griego, Tran,
/// Moses, "A Distributed Deterministic Spiral Search Algorithm for Swarms", IROS 2016)
/// as an out-of-tree formica controller, id "ddsa".
///
/// Each of the team's N robots walks its own square spiral outward from the nest.
/// The spirals interleave: robot i's rings are the squares of cells at Chebyshev
/// distance R = (k N + i + 1) s from the nest (k = 0, 1, 2, ...; s the ring spacing in
/// cells), so the team walks every s-th ring once. A robot walks a ring, steps
/// diagonally outward to its next ring, and so on. When it finds a resource the
/// world carries it home; the robot then travels back to where it left off and
/// resumes. Cells outside the arena are skipped: the robot goes home and travels to
/// the next cell of its path inside the arena. When its path has left the arena the
/// robot is done: it goes home (or stops where it is, a setting) and stays.
///
/// The geometry (SpiralPath) is pure and tested on its own; DdsaPlugin is the
/// controller. Nothing here draws a random number: the search is deterministic
/// given what the world reports.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/plugin.h"

namespace ddsa {

using formica::ArenaGeometry;
using formica::Cell;

/// What a point of a robot's path is for.
enum class PointKind : std::uint8_t {
  kRing,       ///< a cell of one of the robot's own rings
  kConnector,  ///< a cell on the diagonal step out from one ring to the next (another robot's ring)
};

/// One cell of a robot's path.
struct PathPoint {
  Cell cell;                        ///< lattice cell
  PointKind kind = PointKind::kRing;
  int ring = 0;                     ///< Chebyshev radius of the ring it is on or leads to, cells
  /// The cells between the previous point and this one lie outside the arena (or
  /// this is the first point): the robot reaches it by a trip to `approach`, not by
  /// search steps.
  bool jump = false;
  /// For a jump point: an inside neighbour cell (8-neighbourhood) the trip goes to, so
  /// that the first search step after the trip faces this point. Else equal to `cell`.
  Cell approach;
};

/// The spiral of one robot of a team.
struct SpiralSpec {
  int robots = 1;          ///< team size N (>= 1)
  int robot = 0;           ///< this robot, 0..N-1
  int spacing_cells = 1;   ///< s: distance between two consecutive rings of the team, cells (>= 1)
  bool clockwise = false;  ///< walk the rings clockwise (the path mirrored in y)
  double edge_m = 0.0;     ///< cells whose centre lies nearer than this to the arena's edge are outside, m
};

/// The cells of the square ring at Chebyshev radius `radius` (>= 1) around (0, 0), in
/// walking order: counter-clockwise, starting at the cell after the south-east corner
/// (radius, -radius + 1) and ending on that corner (8 radius cells).
std::vector<Cell> RingOffsets(int radius);

/// Whether a cell counts as inside the arena: on the lattice, and its centre at
/// least `edge_m` from every edge.
bool Inside(const ArenaGeometry& arena, Cell c, double edge_m);

/// The Chebyshev radius beyond which no ring around the nest has a cell on the lattice.
int LastRadius(const ArenaGeometry& arena);

/// One robot's whole path, inside the arena, in walking order: ring after ring
/// (radii (k N + i + 1) s up to LastRadius), each ring followed by the diagonal
/// connector to the next. The first point, and each point that follows cells
/// outside the arena, is a jump. Throws std::invalid_argument on a bad spec.
std::vector<PathPoint> SpiralPath(const ArenaGeometry& arena, const SpiralSpec& spec);

/// The ring spacing in cells that a genome value (search steps) stands for:
/// the value rounded to the nearest whole number, at least 1.
int SpacingCells(double value);

/// The registered controller, id "ddsa": one parameter (the ring spacing) and its
/// fixed settings (see settings() and README.md).
class DdsaPlugin final : public formica::ControllerPlugin {
 public:
  std::string id() const override { return "ddsa"; }
  std::string description() const override;
  const std::vector<formica::ParameterSpec>& parameters() const override;
  std::vector<formica::SettingSpec> settings() const override;
  std::unique_ptr<formica::TeamController> MakeTeam(const formica::Genome& genome,
                                                    const formica::TeamContext& context) const override;
};

/// Registers DdsaPlugin (the plug-in's entry point calls it).
void RegisterDdsa(formica::Registry& registry);

}  // namespace ddsa
