// Registers the grid engine ("grid").
#include "core/registry.h"
#include "grid/grid_engine.h"

namespace formica {
void RegisterGridEngine(Registry& registry) { registry.Add(std::make_unique<grid::GridEngine>()); }
}  // namespace formica
