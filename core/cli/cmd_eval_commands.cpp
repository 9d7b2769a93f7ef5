// sortcell eval-commands DIR [--misses] [--json]
// Measures how many commands about placing an object somewhere the understanding
// reads, over published robot-command corpora (CLIPort templates, Language-Table,
// CALVIN; the layout of ../shared/data/commands). Which lines are place commands
// comes from each corpus's task labels, never from our own parse.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "commands.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::cli {
namespace {

namespace fs = std::filesystem;

struct Item {
  std::string corpus, label, text;
  bool place = false;
  std::string expected_location;  // left/right when the label says so
};

std::vector<std::pair<std::string, std::string>> read_tsv(const fs::path& file) {
  std::vector<std::pair<std::string, std::string>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    rows.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return rows;
}

std::vector<Item> calvin(const fs::path& dir) {
  // Place tasks put a block somewhere; the rest rotate, lift, open, switch or slide doors.
  static const std::regex place(
      R"(^(place_in_.*|push_into_drawer|stack_block|push_\w+_block_(left|right))$)");
  static const std::regex side(R"(_(left|right)$)");
  std::vector<Item> items;
  for (const auto& [label, text] : read_tsv(dir / "calvin_new_playtable.tsv")) {
    Item item{"CALVIN", label, text, std::regex_match(label, place), {}};
    std::smatch m;
    if (item.place && std::regex_search(label, m, side)) item.expected_location = m[1];
    items.push_back(item);
  }
  return items;
}

std::vector<Item> language_table(const fs::path& dir) {
  // Every family moves a block somewhere except pointing at one and pulling blocks apart.
  std::vector<Item> items;
  for (const auto& [label, text] : read_tsv(dir / "language_table_instructions_sampled.tsv"))
    items.push_back(
        {"Language-Table", label, text, label != "point2block" && label != "separate_blocks", {}});
  return items;
}

std::vector<Item> cliport(const fs::path& dir) {
  // Slots are filled from the corpus's own vocabularies (train colours, object names).
  std::vector<std::string> colours, objects;
  std::ifstream slots(dir / "cliport_slots.txt");
  std::string line;
  bool in_objects = false;
  while (std::getline(slots, line)) {
    if (line.rfind("[TRAIN_COLORS]", 0) == 0) {
      std::istringstream words(line.substr(14));
      for (std::string w; words >> w;) colours.push_back(w);
    }
    if (!line.empty() && line[0] == '[') {
      in_objects = line.rfind("[packing_google_objects obj", 0) == 0;
      continue;
    }
    if (in_objects && !line.empty() && objects.size() < 12) objects.push_back(line);
  }
  if (colours.empty()) colours = {"red"};
  if (objects.empty()) objects = {"object"};
  static const std::regex slot(R"(\{(\w+)\})");
  static const std::regex place_verb(R"(^(put|pack|stack|place|move|push)\b)");
  std::vector<Item> items;
  for (const auto& [label, text] : read_tsv(dir / "cliport_lang_templates.tsv")) {
    const bool has_slots = text.find('{') != std::string::npos;
    const std::size_t variants = has_slots ? colours.size() : 1;
    for (std::size_t v = 0; v < variants; ++v) {
      std::string filled;
      auto begin = std::sregex_iterator(text.begin(), text.end(), slot);
      std::size_t last = 0;
      for (auto it = begin; it != std::sregex_iterator(); ++it) {
        filled += text.substr(last, static_cast<std::size_t>(it->position()) - last);
        const std::string name = (*it)[1];
        if (name == "obj" && label.rfind("towers", 0) == 0)
          filled += colours[v % colours.size()];
        else if (name == "obj")
          filled += objects[v % objects.size()];
        else if (name == "place" || name == "square_color")
          filled += colours[(v + 1) % colours.size()];
        else if (name == "loc")
          filled += label.rfind("towers", 0) == 0 ? "middle of the stand" : "";
        else if (name == "direction")
          filled += "left to right";
        else if (name == "row")
          filled += "bottom";
        else if (name == "blocks")
          filled += "the " + colours[v] + " blocks";
        else
          filled += colours[v % colours.size()];
        last = static_cast<std::size_t>(it->position() + it->length());
      }
      filled += text.substr(last);
      items.push_back({"CLIPort", label, filled, std::regex_search(filled, place_verb), {}});
    }
  }
  return items;
}

}  // namespace

void add_eval_commands_command(CLI::App& root) {
  struct Options {
    std::string dir;
    std::string lexicon;
    bool misses = false;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand(
      "eval-commands",
      "Measure how many corpus place-commands are understood (CLIPort, Language-Table, CALVIN)");
  cmd->add_option("dir", o->dir, "Folder of the corpora (e.g. ../shared/data/commands)")
      ->required();
  cmd->add_option("--lexicon", o->lexicon,
                  "Folder of en.yaml and zh.yaml (default: the installed one)");
  cmd->add_flag("--misses", o->misses, "List every place command that was not understood");
  cmd->add_flag("--json", o->json, "Print the figures as JSON");
  cmd->callback([o] {
    auto nlu = understanding::Understanding::load(
        o->lexicon.empty() ? understanding::default_lexicon_dir() : fs::path(o->lexicon));
    if (!nlu) return finish(user_error(nlu.error()));
    std::vector<Item> items;
    for (auto* corpus : {&cliport, &language_table, &calvin})
      for (auto& item : (*corpus)(o->dir)) items.push_back(std::move(item));
    if (items.empty())
      return finish(
          user_error(o->dir +
                     ": error: no corpus files found (expected calvin_new_playtable.tsv, "
                     "language_table_instructions_sampled.tsv, cliport_lang_templates.tsv)"));

    struct Tally {
      int place = 0, understood = 0, complete = 0, other = 0, other_complete = 0;
    };
    std::map<std::string, Tally> tallies;
    std::vector<std::string> misses, false_accepts;
    for (const auto& item : items) {
      const Command c = nlu->understand(item.text, "en");
      Tally& t = tallies[item.corpus];
      const bool destination = c.destination.name || c.destination.location;
      if (item.place) {
        ++t.place;
        bool ok = c.intent == Intent::Sort && c.object.name && destination;
        if (ok && !item.expected_location.empty())
          ok = c.destination.location == item.expected_location;
        t.understood += ok;
        t.complete += ok && c.complete;
        if (!ok)
          misses.push_back(item.corpus + " " + item.label + ": " + item.text + "  ->  " +
                           understanding::command_to_json(c));
      } else {
        ++t.other;
        t.other_complete += c.complete;
        if (c.complete) false_accepts.push_back(item.corpus + " " + item.label + ": " + item.text);
      }
    }
    if (o->json) {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [corpus, t] : tallies)
        j[corpus] = {{"place_commands", t.place},
                     {"understood", t.understood},
                     {"complete", t.complete},
                     {"other_commands", t.other},
                     {"other_read_as_complete_rule", t.other_complete}};
      if (o->misses) j["misses"] = misses;
      std::cout << j.dump(2) << '\n';
      return finish(kExitDone);
    }
    std::printf("%-16s %8s %11s %9s %8s %14s\n", "corpus", "place", "understood", "complete",
                "other", "other->rule");
    Tally all;
    for (const auto& [corpus, t] : tallies) {
      std::printf("%-16s %8d %5d %4.1f%% %9d %8d %14d\n", corpus.c_str(), t.place, t.understood,
                  t.place ? 100.0 * t.understood / t.place : 0.0, t.complete, t.other,
                  t.other_complete);
      all.place += t.place, all.understood += t.understood, all.complete += t.complete;
      all.other += t.other, all.other_complete += t.other_complete;
    }
    std::printf("%-16s %8d %5d %4.1f%% %9d %8d %14d\n", "all", all.place, all.understood,
                all.place ? 100.0 * all.understood / all.place : 0.0, all.complete, all.other,
                all.other_complete);
    if (o->misses) {
      std::cout << "\nplace commands not understood (" << misses.size() << "):\n";
      for (const auto& m : misses) std::cout << "  " << m << '\n';
      std::cout << "\nother commands read as a complete rule (" << false_accepts.size() << "):\n";
      for (const auto& m : false_accepts) std::cout << "  " << m << '\n';
    }
    finish(kExitDone);
  });
}

}  // namespace sortcell::cli
