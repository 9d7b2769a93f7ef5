#include <iostream>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"

namespace sortcell::cli {

int user_error(const std::string& message) {
  // Diagnostics that already carry "FILE:...: error:" are printed as they are.
  if (message.find(": error: ") != std::string::npos)
    std::cerr << message << '\n';
  else
    std::cerr << "sortcell: error: " << message << '\n';
  return kExitUserError;
}

int user_error(const Error& error) { return user_error(error.message); }

std::string default_config_option() { return kernel::default_config_path().string(); }

}  // namespace sortcell::cli
