// The bad-input catalogue: every case of cases.yaml runs the real `sortcell`
// executable on one malformed input, in a scratch copy of a state folder that
// holds a rule base and a simulated world. Each case checks the exit code, the
// first line of stderr, and that no stored file changed (a corrupt file may only
// be set aside, byte for byte, when the case says so).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kCases = SORTCELL_BAD_INPUT_DIR;        // tests/bad_input
const fs::path kConfigs = SORTCELL_CONFIG_DIR;         // configs/
const fs::path kScratch = SORTCELL_BAD_INPUT_SCRATCH;  // in the build tree
const char* const kSortcell = SORTCELL_EXE;
// The shipped configs whose default state folders ($XDG_STATE_HOME/sortcell/<stem>) get copies too.
const char* const kStateStems[] = {"fruit_cell", "fruit_cell_speech", "program_cell"};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Every regular file under `root`, by its path relative to root, with its content hash.
std::map<std::string, std::uint64_t> snapshot(const fs::path& root) {
  std::map<std::string, std::uint64_t> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file())
      files[fs::relative(e.path(), root).string()] = fnv1a(read_file(e.path()));
  }
  return files;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

struct Scratch {
  fs::path root, state, input;
  std::string expand(std::string s) const {
    s = replace_all(s, "{dir}", kCases.string());
    s = replace_all(s, "{configs}", kConfigs.string());
    s = replace_all(s, "{state}", state.string());
    s = replace_all(s, "{tmp}", input.string());
    return s;
  }
};

// A fresh scratch tree: root/state (for --state), root/xdg/sortcell/<stem> (config defaults),
// root/in (generated inputs), each state a copy of tests/bad_input/state.
Scratch make_scratch(const std::string& name) {
  Scratch s;
  s.root = kScratch / name;
  fs::remove_all(s.root);
  s.state = s.root / "state";
  s.input = s.root / "in";
  fs::create_directories(s.input);
  fs::copy(kCases / "state", s.state, fs::copy_options::recursive);
  fs::create_directories(s.root / "xdg" / "sortcell");
  for (const char* stem : kStateStems)
    fs::copy(kCases / "state", s.root / "xdg" / "sortcell" / stem, fs::copy_options::recursive);
  return s;
}

struct Outcome {
  int exit_code = -1;
  int signal = 0;
  std::string out, err;
};

// Runs sortcell with argv, stdin from `input` (or /dev/null), stdout and stderr to files.
Outcome run_sortcell(const std::vector<std::string>& args, const fs::path& input,
                     const Scratch& scratch) {
  const fs::path out_file = scratch.root / "stdout.txt", err_file = scratch.root / "stderr.txt";
  std::vector<std::string> argv{kSortcell};
  argv.insert(argv.end(), args.begin(), args.end());
  // The model-view cache is shared by all cases (it is not stored data, and rebuilding it is slow).
  const auto exit = sortcell::testing::run_child(
      argv,
      {{"XDG_STATE_HOME", (scratch.root / "xdg").string()},
       {"XDG_CACHE_HOME", (kScratch / "cache").string()},
       {"SORTCELL_PLUGIN_PATH", std::nullopt},
       {"SORTCELL_FAULTS", std::nullopt}},
      {.in = input.empty() ? fs::path("/dev/null") : input, .out = out_file, .err = err_file});
  Outcome o;
  o.exit_code = exit.exit_code;
  o.signal = exit.signal;
  o.out = read_file(out_file);
  o.err = read_file(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return o;
}

// `generate: {file, text, bytes}`: `text` repeated (one space apart) up to `bytes`.
void generate(const YAML::Node& g, const Scratch& scratch) {
  const std::string text = g["text"].as<std::string>();
  const std::size_t bytes = g["bytes"].as<std::size_t>();
  std::string body;
  body.reserve(bytes + text.size() + 1);
  while (body.size() < bytes) body += text + ' ';
  body.resize(bytes);
  if (g["newline"] && g["newline"].as<bool>()) body.back() = '\n';
  std::ofstream(scratch.input / g["file"].as<std::string>(), std::ios::binary) << body;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    const std::size_t n = c < 0x80         ? 0
                          : (c >> 5) == 6  ? 1
                          : (c >> 4) == 14 ? 2
                          : (c >> 3) == 30 ? 3
                                           : 9;
    if (n == 9 || i + n >= s.size() + (n == 0)) return false;
    for (std::size_t k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    i += n + 1;
  }
  return true;
}

void run_case(const YAML::Node& c) {
  const std::string name = c["name"].as<std::string>();
  const Scratch scratch = make_scratch(name);
  if (c["generate"]) generate(c["generate"], scratch);
  if (c["put"]) {  // stored files replaced by the case's own (a corrupt rule base, a world)
    for (const auto& kv : c["put"])
      fs::copy_file(kCases / kv.second.as<std::string>(),
                    scratch.state / kv.first.as<std::string>(),
                    fs::copy_options::overwrite_existing);
  }
  std::vector<std::string> args;
  for (const auto& a : c["run"]) {
    const std::string arg = scratch.expand(a.as<std::string>());
    if (arg.empty() || arg[0] != '@') {
      args.push_back(arg);
      continue;
    }
    // @FILE: the file's words as arguments of at most 64 KiB (Linux caps one at 128 KiB).
    std::istringstream words(read_file(arg.substr(1)));
    std::string word;
    args.emplace_back();
    while (words >> word) {
      if (args.back().size() + word.size() + 1 > 65536) args.emplace_back();
      args.back() += (args.back().empty() ? "" : " ") + word;
    }
  }
  const fs::path input = c["stdin"] ? fs::path(scratch.expand(c["stdin"].as<std::string>())) : "";

  const auto before = snapshot(scratch.root);
  const Outcome o = run_sortcell(args, input, scratch);
  const auto after = snapshot(scratch.root);

  std::string command = "sortcell";
  for (const auto& a : args) command += " " + (a.size() > 200 ? a.substr(0, 200) + "..." : a);
  INFO("case " << name << ": " << command);
  INFO("stderr:\n" << o.err.substr(0, 2000));
  REQUIRE_MESSAGE(o.signal == 0, "sortcell died of signal " << o.signal);
  CHECK(o.exit_code == c["exit"].as<int>());

  const std::string line = first_line(o.err);
  if (c["stderr"]) {
    const std::string pattern = c["stderr"].as<std::string>();
    CHECK_MESSAGE(std::regex_search(line, std::regex(pattern)),
                  "first stderr line '" << line << "' does not match /" << pattern << "/");
  } else {
    CHECK_MESSAGE(o.err.empty(), "expected no stderr, got '" << line << "'");
  }
  if (c["stdout"]) {
    const std::string pattern = c["stdout"].as<std::string>();
    CHECK_MESSAGE(std::regex_search(o.out, std::regex(pattern)),
                  "stdout does not match /" << pattern << "/: " << o.out.substr(0, 300));
    // JSON must be UTF-8 whatever the input (a dialogue transcript echoes the user's bytes).
    if (o.out.rfind('{', 0) == 0) CHECK_MESSAGE(valid_utf8(o.out), "JSON on stdout is not UTF-8");
  }

  // No stored file changed; a set-aside file survives byte for byte beside the original.
  std::map<std::string, std::string> moved;
  if (c["set_aside"])
    for (const auto& f : c["set_aside"]) {
      const std::string from = "state/" + f.as<std::string>();
      moved[from] = from + ".corrupt-1";
    }
  for (const auto& [path, hash] : before) {
    const auto m = moved.find(path);
    const std::string now = m == moved.end() ? path : m->second;
    const auto it = after.find(now);
    CHECK_MESSAGE(it != after.end(), "stored file " << path << " is gone");
    if (it != after.end()) CHECK_MESSAGE(it->second == hash, "stored file " << path << " changed");
  }
  fs::remove_all(scratch.root);
}

}  // namespace

TEST_CASE("bad input: every case of the catalogue is refused clearly and loses nothing") {
  const YAML::Node cases = YAML::LoadFile((kCases / "cases.yaml").string());
  REQUIRE(cases.IsSequence());
  CHECK(cases.size() >= 50);
  for (const auto& c : cases) {
    SUBCASE(c["name"].as<std::string>().c_str()) { run_case(c); }
  }
}
