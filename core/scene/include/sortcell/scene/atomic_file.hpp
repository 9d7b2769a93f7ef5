// Writing files so that a crash never leaves a half-written one behind.
#pragma once

#include <filesystem>
#include <string_view>

#include "sortcell/result.hpp"

namespace sortcell::scene {

// Writes `contents` to a temporary file beside `path`, flushes it, then renames
// it over `path`. The parent folder is created when missing.
Status write_file_atomic(const std::filesystem::path& path, std::string_view contents);

}  // namespace sortcell::scene
