// Shared by `recognise` and `eval`: the cell's containers as semantic-map objects
// and the per-stage timing JSON.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/kernel/containers.hpp"
#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::cli {

// The cell's containers as semantic-map objects: the kernel's.
using kernel::add_containers;
using kernel::cell_containers;

// {"preprocess": 1.2, ..., "total": 4.1}
std::string timings_json(const std::vector<std::pair<std::string, double>>& stage_ms,
                         double total_ms);

}  // namespace sortcell::cli
