// Tests that drive a helper script written apart from sortcell (a renderer or ray caster
// in Python, say) run it through here: what the machine cannot run skips the test with a
// message, and any other failure fails it.
#pragma once

#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace sortcell::conformance {

// Runs `command` through the shell. False, after a message naming `needs`, when it cannot
// run here: no shell, the shell's "command not found" (127) or the script's own "skipped"
// (77, the Automake convention: say, python3 without numpy). True when it succeeded.
inline bool run_helper_script(const std::string& command, const std::string& needs) {
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) == 77 ||
      WEXITSTATUS(status) == 127) {
    MESSAGE(needs << " missing, skipped: " << command);
    return false;
  }
  REQUIRE_MESSAGE(WEXITSTATUS(status) == 0, command);
  return true;
}

}  // namespace sortcell::conformance
