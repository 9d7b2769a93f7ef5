// The containers that stand in a cell's slots, as semantic-map objects.
#pragma once

#include <vector>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::kernel {

// The simulated world's containers when there is one, else the config's world
// spec, else the default world (baskets left and right) — only those whose
// location the cell has a slot for.
Result<std::vector<WorldDestination>> cell_containers(Cell& cell);

// Appends them as category="container" objects, ids following the map's.
void add_containers(SemanticMap& map, const std::vector<WorldDestination>& containers);

}  // namespace sortcell::kernel
