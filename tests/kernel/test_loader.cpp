#include <doctest/doctest.h>
#include <sys/stat.h>

#include "sortcell/kernel/loader.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene_source.hpp"
#include "sortcell/conformance/environment.hpp"
#include "test_support.hpp"

using namespace sortcell;
using namespace sortcell::kernel;
using sortcell::test::contains;

namespace {
SearchPolicy fakes_policy() {
  SearchPolicy p;
  p.folders = {SORTCELL_FAKE_PLUGIN_DIR};
  return p;
}
}  // namespace

TEST_CASE("a plugin is found by name in the search folders") {
  auto lib = find_plugin("fake_recogniser", {}, fakes_policy());
  REQUIRE_MESSAGE(lib.ok(), (lib.ok() ? "" : lib.message()));
  CHECK((*lib)->info().interface_id == "sortcell.Recogniser");
  CHECK((*lib)->info().path.is_absolute());
}

TEST_CASE("a missing plugin lists the paths tried and the plugins available") {
  auto lib = find_plugin("no_such_plugin", {}, fakes_policy());
  REQUIRE_FALSE(lib.ok());
  CHECK(contains(lib.message(), "plugin 'no_such_plugin' not found"));
  CHECK(contains(lib.message(), std::string(SORTCELL_FAKE_PLUGIN_DIR) + "/libsortcell_no_such_plugin.so"));
  CHECK(contains(lib.message(), "available plugins: "));
  CHECK(contains(lib.message(), "fake_joint_bus"));
}

TEST_CASE("the current directory is never searched by default") {
  const auto policy = default_search_policy();
  const auto cwd = std::filesystem::current_path();
  for (const auto& f : policy.folders) CHECK(f != cwd);
}

TEST_CASE("broken plugin libraries are refused with what was expected and found") {
  SUBCASE("wrong ABI version") {
    auto lib = PluginLibrary::open(sortcell::test::broken("broken_abi"));
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "plugin ABI version 999, this sortcell expects 1"));
  }
  SUBCASE("wrong magic") {
    auto lib = PluginLibrary::open(sortcell::test::broken("broken_magic"));
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "not a sortcell plugin (descriptor magic 0xdeadbeef"));
  }
  SUBCASE("wrong descriptor size") {
    auto lib = PluginLibrary::open(sortcell::test::broken("broken_size"));
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "plugin descriptor is 8 bytes, expected"));
  }
  SUBCASE("missing descriptor symbol") {
    auto lib = PluginLibrary::open(sortcell::test::broken("broken_nosymbol"));
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "no 'sortcell_plugin_descriptor' symbol"));
  }
  SUBCASE("not a shared library at all") {
    sortcell::test::Scratch dir;
    auto p = dir.write("libsortcell_text.so", "this is text");
    auto lib = PluginLibrary::open(p);
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), p.string() + ": cannot load plugin library"));
  }
  SUBCASE("a missing file") {
    auto lib = find_plugin("fake_recogniser", "/nonexistent/libsortcell_fake_recogniser.so", fakes_policy());
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "does not exist"));
  }
}

TEST_CASE("a plugin of another interface is refused") {
  auto lib = PluginLibrary::open(sortcell::test::fake("fake_scene_source"));
  REQUIRE(lib.ok());
  auto wrong = (*lib)->create<Recogniser>();
  REQUIRE_FALSE(wrong.ok());
  CHECK(contains(wrong.message(), "implements sortcell.SceneSource, expected sortcell.Recogniser"));
}

TEST_CASE("an explicit library path must hold the plugin it is named for") {
  auto lib = find_plugin("fake_recogniser", sortcell::test::fake("fake_speech"), fakes_policy());
  REQUIRE_FALSE(lib.ok());
  CHECK(contains(lib.message(), "this library is plugin 'fake_speech', expected 'fake_recogniser'"));
}

TEST_CASE("trust: world-writable plugins and folders are refused unless allowed") {
  sortcell::test::Scratch dir;
  const auto copy = dir.path() / "libsortcell_fake_recogniser.so";
  std::filesystem::copy_file(sortcell::test::fake("fake_recogniser"), copy);
  SearchPolicy policy;
  policy.folders = {dir.path()};

  SUBCASE("a world-writable file") {
    ::chmod(copy.c_str(), 0777);
    auto lib = find_plugin("fake_recogniser", {}, policy);
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "is world-writable"));
    policy.allow_untrusted = true;
    CHECK(find_plugin("fake_recogniser", {}, policy).ok());
  }
  SUBCASE("a world-writable folder") {
    ::chmod(dir.path().c_str(), 0777);
    auto lib = find_plugin("fake_recogniser", copy, policy);
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), "world-writable (anyone could put a plugin there)"));
  }
  SUBCASE("a symlink to a file in a world-writable folder") {
    sortcell::test::Scratch open_dir;
    ::chmod(open_dir.path().c_str(), 0777);
    const auto target = open_dir.path() / "libsortcell_fake_recogniser.so";
    std::filesystem::rename(copy, target);
    std::filesystem::create_symlink(target, copy);
    auto lib = find_plugin("fake_recogniser", {}, policy);
    REQUIRE_FALSE(lib.ok());
    CHECK(contains(lib.message(), open_dir.path().string()));
  }
}

TEST_CASE("an instance keeps its library loaded after every other handle is gone") {
  std::shared_ptr<SceneSource> source;
  {
    auto lib = PluginLibrary::open(sortcell::test::fake("fake_scene_source"));
    REQUIRE(lib.ok());
    auto created = (*lib)->create<SceneSource>();
    REQUIRE(created.ok());
    source = *created;
  }
  sortcell::conformance::TestEnvironment env;
  REQUIRE(source->configure(env.context(), [] {
    Params p;
    p.set("fail_on", std::vector<std::string>{});
    p.set("throw_on", std::vector<std::string>{});
    p.set("width", std::int64_t{2});
    p.set("height", std::int64_t{2});
    return p;
  }()).ok());
  auto frame = source->grab();  // code of the library still mapped
  REQUIRE(frame.ok());
  CHECK(frame->cloud->size() == 4);
  source.reset();  // destroyed through the plugin's own destroy
  // Data the plugin returned stays valid: its library is never unmapped.
  CHECK(frame->cloud->size() == 4);
  frame = make_error("released");
}

TEST_CASE("exceptions inside a plugin become errors naming the plugin") {
  auto lib = PluginLibrary::open(sortcell::test::fake("fake_scene_source"));
  REQUIRE(lib.ok());
  sortcell::conformance::TestEnvironment env("camera");
  SUBCASE("in configure") {
    auto src = *(*lib)->create<SceneSource>();
    auto params = sortcell::conformance::check_params(**lib, "{throw_on: [configure]}");
    auto status = src->configure(env.context(), params.params);
    REQUIRE_FALSE(status.ok());
    CHECK(contains(status.message(), "plugin 'camera': configure() failed with an exception: fake failure"));
  }
  SUBCASE("in a domain call") {
    auto src = sortcell::conformance::configured<SceneSource>(**lib, env, "{throw_on: [grab]}");
    auto frame = src->grab();
    REQUIRE_FALSE(frame.ok());
    CHECK(contains(frame.message(), "plugin 'camera': grab() failed with an exception"));
  }
  SUBCASE("an error value passes through") {
    auto src = sortcell::conformance::configured<SceneSource>(**lib, env, "{fail_on: [grab]}");
    auto frame = src->grab();
    REQUIRE_FALSE(frame.ok());
    CHECK(contains(frame.message(), "fake failure in grab"));
  }
}
