// The cell config loader with its validation: the YAML is written to a file
// and read by load_cell_config, as `sortcell config check` does (without opening
// plugin libraries); each plugin's params then go through the kernel's parameter
// validation against a declaration with one parameter of every type.
#pragma once

#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/params.hpp"

namespace sortcell::fuzz {

inline const ParamSpecs& fuzz_param_specs() {
  static const ParamSpecs specs = {
      param_bool("flag", false, "a bool"),
      param_int("count", 3, 0, 100, "an int"),
      param_double("voxel", 0.005, 0.001, 0.05, "a double"),
      param_string("mode", "a", "a string with choices", {"a", "b"}),
      param_string("text", "", "a free string"),
      param_path("path", std::nullopt, "an optional path"),
      param_doubles("seed", {0.0, 1.0}, "a list of doubles"),
      param_strings("words", {}, "a list of strings"),
      param_node("tree", "a free-form node"),
  };
  return specs;
}

inline int fuzz_one_cell_config(const std::uint8_t* data, std::size_t size) {
  const auto path = write_input(data, size, "cell.yaml");
  auto config = kernel::load_cell_config(path, /*check_plugins=*/false);
  if (!config) {
    require(!config.message().empty(), "a refused config has a diagnostic");
    return 0;
  }
  for (const auto& [role, choice] : config->plugins) {
    auto check = validate_params(choice.params, fuzz_param_specs(), path.string(), choice.plugin,
                                 path.parent_path());
    for (const auto& problem : check.problems)
      require(!problem.message.empty(), "a parameter problem has a message");
  }
  return 0;
}

}  // namespace sortcell::fuzz
