// Finding plugin libraries: the search order, the trust rule, and the listing.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sortcell/plugin_library.hpp"
#include "sortcell/result.hpp"

namespace sortcell::kernel {

struct SearchPolicy {
  std::vector<std::filesystem::path> folders;  // SORTCELL_PLUGIN_PATH, then the install folder
  bool allow_untrusted = false;                // accept world-writable files and folders
};

// SORTCELL_PLUGIN_PATH (':'-separated) followed by the kernel's own plugin
// folder (<exe>/../lib/sortcell/plugins). Never the current directory.
SearchPolicy default_search_policy(bool allow_untrusted = false);

// The reason a path may not be loaded (world-writable file or folder), or empty.
std::string trust_problem(const std::filesystem::path& file);

// Opens a plugin by explicit library path (when given) or by name through the
// policy's folders. A failure lists the paths tried, the loader's message and
// the names that are available.
Result<std::shared_ptr<PluginLibrary>> find_plugin(const std::string& name,
                                                   const std::filesystem::path& library,
                                                   const SearchPolicy& policy);

struct Listing {
  std::vector<std::shared_ptr<PluginLibrary>> plugins;
  std::vector<std::string> problems;  // files that look like plugins but did not load
};
Listing list_plugins(const SearchPolicy& policy);

}  // namespace sortcell::kernel
