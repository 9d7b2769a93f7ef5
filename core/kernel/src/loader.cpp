#include "sortcell/kernel/loader.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <set>
#include <sstream>

namespace sortcell::kernel {
namespace fs = std::filesystem;

namespace {

fs::path executable_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

bool world_writable(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && (st.st_mode & S_IWOTH);
}

std::string file_name_for(const std::string& name) { return "libsortcell_" + name + ".so"; }

bool looks_like_plugin(const fs::path& p) {
  const std::string f = p.filename().string();
  return f.rfind("libsortcell_", 0) == 0 && p.extension() == ".so" &&
         f != "libsortcell_interfaces.so";
}

}  // namespace

SearchPolicy default_search_policy(bool allow_untrusted) {
  SearchPolicy policy;
  policy.allow_untrusted = allow_untrusted;
  if (const char* env = std::getenv("SORTCELL_PLUGIN_PATH")) {
    std::stringstream in(env);
    std::string item;
    while (std::getline(in, item, ':')) {
      if (!item.empty()) policy.folders.emplace_back(fs::absolute(item).lexically_normal());
    }
  }
  const fs::path own = executable_dir() / ".." / "lib" / "sortcell" / "plugins";
  std::error_code ec;
  if (fs::is_directory(own, ec)) policy.folders.push_back(fs::weakly_canonical(own));
  return policy;
}

std::string trust_problem(const fs::path& file) {
  std::error_code ec;
  // The real file, so a symlink cannot smuggle in a file from elsewhere.
  const fs::path real = fs::weakly_canonical(file, ec);
  if (world_writable(real)) return real.string() + " is world-writable (anyone could replace it)";
  // The folder that holds the real file: anyone could drop a plugin into a world-writable one.
  if (world_writable(real.parent_path()))
    return "its folder " + real.parent_path().string() +
           " is world-writable (anyone could put a plugin there)";
  return {};
}

namespace {
// A file found in a search folder must really lie in one: a symlink there must not
// pull in a library from elsewhere. (An explicit `library:` path is the config's choice.)
std::string outside_problem(const fs::path& file, const SearchPolicy& policy) {
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(file, ec);
  for (const auto& folder : policy.folders) {
    if (real.parent_path() == fs::weakly_canonical(folder, ec)) return {};
  }
  return "it is a symlink to " + real.string() + ", outside the plugin search path";
}

// `searched`: the file was found in a search folder (not named by the config).
Result<std::shared_ptr<PluginLibrary>> open_trusted(const fs::path& path,
                                                    const SearchPolicy& policy,
                                                    bool searched = true) {
  if (!policy.allow_untrusted) {
    std::string problem = trust_problem(path);
    if (problem.empty() && searched) problem = outside_problem(path, policy);
    if (!problem.empty())
      return make_error(path.string() + ": refused to load plugin: " + problem +
                        "; set allow_untrusted_plugins: true in the cell config to load it anyway");
  }
  return PluginLibrary::open(path);
}
}  // namespace

Listing list_plugins(const SearchPolicy& policy) {
  Listing listing;
  std::set<fs::path> seen;
  for (const auto& folder : policy.folders) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      if (looks_like_plugin(entry.path())) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (!seen.insert(fs::weakly_canonical(f)).second) continue;
      auto lib = open_trusted(f, policy);
      if (lib) {
        listing.plugins.push_back(*lib);
      } else {
        listing.problems.push_back(lib.message());
      }
    }
  }
  return listing;
}

Result<std::shared_ptr<PluginLibrary>> find_plugin(const std::string& name, const fs::path& library,
                                                   const SearchPolicy& policy) {
  if (!library.empty()) {
    std::error_code ec;
    if (!fs::exists(library, ec))
      return make_error(library.string() + ": plugin library '" + name + "' does not exist");
    auto lib = open_trusted(library, policy, false);
    if (!lib) return lib;
    if ((*lib)->info().name != name)
      return make_error(library.string() + ": this library is plugin '" + (*lib)->info().name +
                        "', expected '" + name + "'");
    return lib;
  }
  std::string tried;
  std::string load_errors;
  for (const auto& folder : policy.folders) {
    const fs::path candidate = folder / file_name_for(name);
    tried += "\n  " + candidate.string();
    std::error_code ec;
    if (!fs::exists(candidate, ec)) continue;
    auto lib = open_trusted(candidate, policy);
    if (lib && (*lib)->info().name == name) return lib;
    load_errors += "\n  " + (lib ? candidate.string() + ": declares the name '" +
                                       (*lib)->info().name + "'"
                                 : lib.message());
  }
  std::string available;
  for (const auto& p : list_plugins(policy).plugins)
    available += (available.empty() ? "" : ", ") + p->info().name;
  std::string message = "plugin '" + name + "' not found; tried:" +
                        (tried.empty() ? std::string("\n  (no plugin folders: set SORTCELL_PLUGIN_PATH)")
                                       : tried);
  if (!load_errors.empty()) message += "\nloader errors:" + load_errors;
  message += "\navailable plugins: " + (available.empty() ? std::string("none") : available);
  return make_error(message);
}

}  // namespace sortcell::kernel
