// sortcell config check FILE...: validates cell configs against the plugins' declarations.
#include <iostream>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"

namespace sortcell::cli {

void add_config_command(CLI::App& root) {
  auto* config = root.add_subcommand("config", "Work with cell config files");
  config->require_subcommand(1);
  auto* check = config->add_subcommand("check", "Check cell configs; report every problem, exit 1 on any");
  auto files = std::make_shared<std::vector<std::string>>();
  check->add_option("FILE", *files, "Cell config files")->required()->check(CLI::ExistingFile);
  check->callback([files] {
    int code = kExitDone;
    for (const auto& f : *files) {
      auto cfg = kernel::load_cell_config(f);
      if (cfg) {
        std::cout << f << ": ok\n";
      } else {
        code = user_error(cfg.error());
      }
    }
    finish(code);
  });
}

}  // namespace sortcell::cli
