// Understanding a command: lexical analysis (tokens tagged from the lexicon),
// syntax pre-processing (irrelevant modifiers dropped), a syntax tree (verb
// root, noun phrases as children, adjectives and localities under their noun
// phrase) and semantic analysis into a sortcell::Command.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/types.hpp"
#include "sortcell/understanding/lexicon.hpp"

namespace sortcell::understanding {

struct SpellIndex;

// Whose left and right the user means: the robot's (default) or the operator's,
// who faces the robot, so operator-left is robot-right.
enum class Viewpoint { Robot, Operator };
Viewpoint viewpoint_from_string(std::string_view name);  // "operator" -> Operator, else Robot
// Turns a location between the robot's and the operator's words (left <-> right).
std::string swap_side(const std::string& location, Viewpoint viewpoint);

// One token of the lexical analysis.
struct Token {
  std::string surface;     // as in the text (lower case); misspellings as typed
  std::string normalised;  // the lexicon surface it matched ("apples" -> "apple")
  WordClass word_class = WordClass::Drop;
  std::string value;               // canonical value from the lexicon
  std::string category;            // Object: its category
  std::vector<LexEntry> readings;  // every lexicon entry of the word; the chosen one first
  bool plural = false;             // English plural form
  bool known = true;               // false: no lexicon entry (word_class is then meaningless)
  bool boundary = false;           // punctuation: ends a clause
};

// A node of the syntax tree. Roots are "command" with the verb as its word
// (or none); children are noun phrases ("np", with role object | destination |
// source | other); their children are modifiers (colour, size, quantity,
// number, locality, marker).
struct SyntaxNode {
  std::string kind;   // command | np | colour | size | quantity | number | locality | marker
  std::string role;   // np: object | destination | source | other
  std::string word;   // surface word(s)
  std::string value;  // canonical value
  std::vector<SyntaxNode> children;
};

using SyntaxTree = SyntaxNode;

struct Analysis {
  Command command;
  std::vector<Command> then;  // the text's further commands ("... and the pears on the right")
  SyntaxNode tree;
  std::vector<Token> tokens;                     // after lexical analysis
  std::vector<std::string> dropped;              // removed by the syntax pre-processing
  std::vector<std::string> unknown;              // words not in the lexicon
  std::map<std::string, std::string> corrected;  // misspelling -> lexicon word
  std::vector<std::string> notes;                // why parts were ignored, for users
  std::string negation;  // the word that kept a sort command from being a rule ("not")
};
// Every command of an analysis, in order: `command`, then `then`.
std::vector<Command> commands(const Analysis& analysis);

class Understanding {
 public:
  // Loads every <lang>.yaml of `dir` (en and zh are required).
  static Result<Understanding> load(const std::filesystem::path& dir);

  // lang: auto | en | zh. auto: text with CJK characters is Chinese.
  Command understand(std::string_view text, std::string lang = "auto",
                     Viewpoint viewpoint = Viewpoint::Robot) const;
  // Every command of the text, in order: `command`, then `then`.
  std::vector<Command> understand_all(std::string_view text, std::string lang = "auto",
                                      Viewpoint viewpoint = Viewpoint::Robot) const;
  SyntaxTree tree(std::string_view text, std::string lang = "auto") const;
  Analysis analyse(std::string_view text, std::string lang = "auto",
                   Viewpoint viewpoint = Viewpoint::Robot) const;

  const Lexicon& lexicon(const std::string& language = "en") const;

  // Lexical analysis alone (exposed for tests and tools).
  std::vector<Token> tokenise(std::string_view text, const std::string& language) const;

 private:
  std::map<std::string, Lexicon> lexicons_;
  std::shared_ptr<const SpellIndex> en_spelling_;
};

// Chinese word segmentation by forward and backward maximum matching over the
// lexicon; the segmentation with fewer words wins, then fewer single-character
// words, then the backward one (the usual bidirectional rule).
std::vector<std::string> segment_forward(std::u32string_view text, const Lexicon& lexicon);
std::vector<std::string> segment_backward(std::u32string_view text, const Lexicon& lexicon);
std::vector<std::string> segment(std::u32string_view text, const Lexicon& lexicon);

// Chinese numerals (一, 两, 十二, 二十三, 一百零五) and digits; -1 when not a number.
int parse_number_zh(std::u32string_view text);

// Damerau-Levenshtein distance (optimal string alignment) between two words.
int edit_distance(std::string_view a, std::string_view b);

// The `sortcell parse` JSON object of DESIGN.md, plus language, dropped,
// unknown and corrected words (and the tree when given).
std::string command_to_json(const Command& command);
// A stored rule in the same JSON, as the command that would have made it.
std::string rule_to_json(const Rule& rule);
std::string analysis_to_json(const Analysis& analysis, bool with_tree);

}  // namespace sortcell::understanding
