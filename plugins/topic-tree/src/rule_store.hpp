// The persistent rule base: a human-readable YAML file with a version field,
// written atomically (temporary file + rename). A file that cannot be read is
// reported and moved aside, never silently replaced.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/rule_matcher.hpp"

namespace sortcell::topic_tree {

inline constexpr int kRuleFileVersion = 1;

// Reads a rule file; errors are `FILE:LINE:COL: error: message`.
Result<std::vector<Rule>> read_rules(const std::filesystem::path& file);
std::string rules_to_yaml(const std::vector<Rule>& rules);
// Writes beside the file, flushes to disk, then renames over it.
Status write_rules(const std::filesystem::path& file, const std::vector<Rule>& rules);
// True when the file declares a version newer than this sortcell reads: such a
// file is not corrupt, and moving it aside would hide it from the newer sortcell.
bool from_newer_version(const std::filesystem::path& file);
// Moves a corrupt file to FILE.corrupt-N (the first free N); returns the new path.
Result<std::filesystem::path> set_aside(const std::filesystem::path& file);

}  // namespace sortcell::topic_tree
