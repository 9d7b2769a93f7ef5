// The plugin trust rule (issue 12): a world-writable plugin, a plugin in a
// world-writable folder, a plugin outside the search path and a symlink that
// points outside it are each refused with their reason, unless the config allows
// it. Permissions are set by mode, so the checks hold when the tests run as root.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/kernel/loader.hpp"
#include "test_support.hpp"

using namespace sortcell;
using namespace sortcell::kernel;
using sortcell::test::contains;
namespace fs = std::filesystem;

namespace {

const std::string kPlugin = "fake_recogniser";
const std::string kFile = "libsortcell_fake_recogniser.so";

fs::path copy_plugin(const fs::path& folder) {
  const fs::path to = folder / kFile;
  fs::copy_file(sortcell::test::fake(kPlugin), to, fs::copy_options::overwrite_existing);
  ::chmod(to.c_str(), 0755);
  return to;
}

SearchPolicy only(const std::vector<fs::path>& folders, bool allow_untrusted = false) {
  SearchPolicy policy;
  policy.folders = folders;
  policy.allow_untrusted = allow_untrusted;
  return policy;
}

// Restores a folder's mode at the end of a test, so the scratch folder can be removed.
struct ModeGuard {
  fs::path path;
  ~ModeGuard() { ::chmod(path.c_str(), 0755); }
};

}  // namespace

TEST_CASE("trust: a world-writable plugin file is refused with its reason unless allowed") {
  sortcell::test::Scratch search;
  const fs::path file = copy_plugin(search.path());
  REQUIRE(::chmod(file.c_str(), 0757) == 0);  // o+w, nothing else unusual

  auto refused = find_plugin(kPlugin, {}, only({search.path()}));
  REQUIRE_FALSE(refused.ok());
  CHECK(contains(refused.message(), file.string() + ": refused to load plugin: " + file.string() +
                                        " is world-writable (anyone could replace it)"));
  CHECK(contains(refused.message(), "set allow_untrusted_plugins: true in the cell config"));
  // An explicit library path gets the same check.
  CHECK_FALSE(find_plugin(kPlugin, file, only({})).ok());

  CHECK(find_plugin(kPlugin, {}, only({search.path()}, true)).ok());
  CHECK(find_plugin(kPlugin, file, only({}, true)).ok());
}

TEST_CASE("trust: a plugin in a world-writable folder is refused with its reason unless allowed") {
  sortcell::test::Scratch search;
  const fs::path file = copy_plugin(search.path());
  ModeGuard guard{search.path()};
  SUBCASE("world-writable") { REQUIRE(::chmod(search.path().c_str(), 0777) == 0); }
  SUBCASE("world-writable with the sticky bit (like /tmp)") {
    REQUIRE(::chmod(search.path().c_str(), 01777) == 0);
  }

  for (const fs::path& library : {fs::path(), file}) {  // found by name, and named by the config
    auto refused = find_plugin(kPlugin, library, only({search.path()}));
    REQUIRE_FALSE(refused.ok());
    CHECK(contains(refused.message(), "refused to load plugin: its folder " +
                                          fs::weakly_canonical(search.path()).string() +
                                          " is world-writable (anyone could put a plugin there)"));
    CHECK(find_plugin(kPlugin, library, only({search.path()}, true)).ok());
  }
}

TEST_CASE("trust: a plugin outside the search path is not loaded unless the config names it") {
  sortcell::test::Scratch search;
  sortcell::test::Scratch elsewhere;
  const fs::path file = copy_plugin(elsewhere.path());

  auto missing = find_plugin(kPlugin, {}, only({search.path()}));
  REQUIRE_FALSE(missing.ok());
  CHECK(contains(missing.message(), "plugin 'fake_recogniser' not found; tried:\n  " +
                                        (search.path() / kFile).string()));
  CHECK_FALSE(contains(missing.message(), elsewhere.path().string()));

  SUBCASE("not even from the current directory") {
    const fs::path cwd = fs::current_path();
    fs::current_path(elsewhere.path());
    auto from_cwd = find_plugin(kPlugin, {}, only({search.path()}));
    fs::current_path(cwd);
    CHECK_FALSE(from_cwd.ok());
    for (const auto& folder : default_search_policy().folders) CHECK(folder != elsewhere.path());
  }
  SUBCASE("an explicit library path in the config is the way to load it") {
    auto named = find_plugin(kPlugin, file, only({search.path()}));
    REQUIRE_MESSAGE(named.ok(), (named.ok() ? "" : named.message()));
    CHECK(fs::equivalent((*named)->info().path, file));
  }
}

TEST_CASE("trust: a symlink in the search path that points outside it is refused unless allowed") {
  sortcell::test::Scratch search;
  sortcell::test::Scratch elsewhere;
  const fs::path target = copy_plugin(elsewhere.path());
  const fs::path link = search.path() / kFile;
  fs::create_symlink(target, link);

  auto refused = find_plugin(kPlugin, {}, only({search.path()}));
  REQUIRE_FALSE(refused.ok());
  CHECK(contains(refused.message(),
                 link.string() + ": refused to load plugin: it is a symlink to " +
                     fs::weakly_canonical(target).string() + ", outside the plugin search path"));
  // `sortcell plugins` shows it as a problem, with the same reason.
  const Listing listing = list_plugins(only({search.path()}));
  CHECK(listing.plugins.empty());
  REQUIRE(listing.problems.size() == 1);
  CHECK(contains(listing.problems[0], "outside the plugin search path"));

  CHECK(find_plugin(kPlugin, {}, only({search.path()}, true)).ok());
  // A symlink to a file in another search folder stays inside the search path.
  CHECK(find_plugin(kPlugin, {}, only({search.path(), elsewhere.path()})).ok());
}

TEST_CASE(
    "trust: the config's allow_untrusted_plugins decides, and the refusal names the config line") {
  sortcell::test::Scratch dir;
  const fs::path file = copy_plugin(dir.path());
  REQUIRE(::chmod(file.c_str(), 0757) == 0);
  const std::string plugins =
      "plugins:\n  recogniser: {plugin: fake_recogniser, library: " + file.string() + "}\n";

  const auto strict = dir.write("strict.yaml", "version: 1\n" + plugins);
  auto refused = load_cell_config(strict);
  REQUIRE_FALSE(refused.ok());
  CHECK(contains(refused.message(), strict.string() + ":3:15: error: plugins.recogniser: "));
  CHECK(contains(refused.message(), "is world-writable (anyone could replace it)"));

  const auto allowing =
      dir.write("allowing.yaml", "version: 1\nallow_untrusted_plugins: true\n" + plugins);
  auto allowed = load_cell_config(allowing);
  CHECK_MESSAGE(allowed.ok(), (allowed.ok() ? "" : allowed.message()));
}
