// sortcell parse [--lang auto|en|zh] [--tree] [--viewpoint robot|operator] TEXT...
// Prints the understood command as one JSON object (DESIGN.md, "sortcell parse details").
#include <iostream>
#include <iterator>

#include "commands.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::cli {

void add_parse_command(CLI::App& root) {
  struct Options {
    std::string lang = "auto";
    std::string viewpoint = "robot";
    std::string lexicon;
    bool tree = false;
    std::vector<std::string> text;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand("parse", "Understand a command and print it as JSON");
  cmd->add_option("--lang", o->lang, "auto (CJK text is Chinese), en or zh")
      ->check(CLI::IsMember({"auto", "en", "zh"}));
  cmd->add_flag("--tree", o->tree, "Also print the syntax tree");
  cmd->add_option("--viewpoint", o->viewpoint, "Whose left and right: robot or operator")
      ->check(CLI::IsMember({"robot", "operator"}));
  cmd->add_option("--lexicon", o->lexicon,
                  "Folder of en.yaml and zh.yaml (default: the installed one)");
  cmd->add_option("text", o->text,
                  "The command (several words are joined with spaces; none: read stdin)");
  cmd->callback([o] {
    auto nlu =
        understanding::Understanding::load(o->lexicon.empty() ? understanding::default_lexicon_dir()
                                                              : std::filesystem::path(o->lexicon));
    if (!nlu) return finish(user_error(nlu.error()));
    std::string text;
    if (o->text.empty()) {
      text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    } else {
      for (const auto& word : o->text) text += (text.empty() ? "" : " ") + word;
    }
    const auto analysis =
        nlu->analyse(text, o->lang, understanding::viewpoint_from_string(o->viewpoint));
    std::cout << understanding::analysis_to_json(analysis, o->tree) << '\n';
    finish(kExitDone);
  });
}

}  // namespace sortcell::cli
