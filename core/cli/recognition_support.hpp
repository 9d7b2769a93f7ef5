// Shared by `recognise` and `eval`: the cell's containers as semantic-map objects
// and the per-stage timing JSON.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::cli {

// The containers that stand in the cell's slots: the simulated world's when there is
// one, else the config's world spec, else the default world (baskets left and right).
Result<std::vector<WorldDestination>> cell_containers(kernel::Cell& cell);

// Appends them as category="container" objects, ids following the map's.
void add_containers(SemanticMap& map, const std::vector<WorldDestination>& containers);

// {"preprocess": 1.2, ..., "total": 4.1}
std::string timings_json(const std::vector<std::pair<std::string, double>>& stage_ms,
                         double total_ms);

}  // namespace sortcell::cli
