// Replays every input fuzzing ever found a problem with (regressions/<target>/)
// and the seed corpora (corpus/<target>/) through the fuzz entry points, so a
// fixed finding stays fixed. An entry point aborts on a broken invariant; a
// sanitizer build also catches memory errors here.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_camera.hpp"
#include "fuzz_can.hpp"
#include "fuzz_cell_config.hpp"
#include "fuzz_pcd.hpp"
#include "fuzz_program.hpp"
#include "fuzz_rule_base.hpp"
#include "fuzz_semantic_map.hpp"
#include "fuzz_understanding.hpp"

namespace fs = std::filesystem;

namespace {

using Entry = int (*)(const std::uint8_t*, std::size_t);

std::vector<fs::path> inputs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Runs every file of `dir`; returns how many ran.
std::size_t replay(const fs::path& dir, Entry entry) {
  std::size_t n = 0;
  for (const auto& file : inputs(dir)) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
    INFO("input: " << file.string());
    CHECK(entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()) == 0);
    ++n;
  }
  return n;
}

void replay_target(const std::string& name, Entry entry) {
  const fs::path fuzz_dir = SORTCELL_FUZZ_DIR;
  const std::size_t found = replay(fuzz_dir / "regressions" / name, entry);
  const std::size_t seeds = replay(fuzz_dir / "corpus" / name, entry);
  MESSAGE(name << ": " << found << " regression input(s), " << seeds << " seed(s)");
  CHECK(seeds > 0);  // every target has seeds; none means the corpus went missing
}

}  // namespace

TEST_CASE("fuzz regressions: robot language") {
  replay_target("program", sortcell::fuzz::fuzz_one_program);
}
TEST_CASE("fuzz regressions: understanding, English") {
  replay_target("understanding_en", sortcell::fuzz::fuzz_one_understanding_en);
}
TEST_CASE("fuzz regressions: understanding, Chinese") {
  replay_target("understanding_zh", sortcell::fuzz::fuzz_one_understanding_zh);
}
TEST_CASE("fuzz regressions: semantic map") {
  replay_target("semantic_map", sortcell::fuzz::fuzz_one_semantic_map);
}
TEST_CASE("fuzz regressions: cell config") {
  replay_target("cell_config", sortcell::fuzz::fuzz_one_cell_config);
}
TEST_CASE("fuzz regressions: rule base") {
  replay_target("rule_base", sortcell::fuzz::fuzz_one_rule_base);
}
TEST_CASE("fuzz regressions: point cloud files") {
  replay_target("pcd", sortcell::fuzz::fuzz_one_pcd);
}
TEST_CASE("fuzz regressions: CAN frames") { replay_target("can", sortcell::fuzz::fuzz_one_can); }
TEST_CASE("fuzz regressions: camera.yaml") {
  replay_target("camera", sortcell::fuzz::fuzz_one_camera);
}
