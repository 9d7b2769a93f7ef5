#include "grammar.hpp"

#include <algorithm>
#include <set>
#include <sstream>

namespace sortcell::speech {
namespace {

using understanding::LexEntry;
using understanding::Lexicon;
using understanding::WordClass;

// One alternative of a rule: a phrase and its weight.
struct Alt {
  std::string phrase;
  double weight = 1.0;
};

class Builder {
 public:
  Builder(const std::function<bool(const std::string&)>& knows, std::vector<std::string>* skipped)
      : knows_(knows), skipped_(skipped) {}

  // A phrase usable in the grammar: JSGF-safe tokens that all have pronunciations.
  bool usable(const std::string& phrase) {
    std::istringstream words(phrase);
    std::string w;
    bool any = false;
    while (words >> w) {
      any = true;
      const bool safe = std::all_of(
          w.begin(), w.end(), [](unsigned char c) { return (c >= 'a' && c <= 'z') || c == '\''; });
      if (!safe || !knows_(w)) {
        if (seen_skips_.insert(phrase).second) skipped_->push_back(phrase);
        return false;
      }
    }
    return any;
  }

  // Adds `phrase` with `weight` to `alts` unless it is unusable or already there.
  void add(std::vector<Alt>& alts, const std::string& phrase, double weight = 1.0) {
    if (!usable(phrase)) return;
    for (auto& a : alts)
      if (a.phrase == phrase) {
        a.weight = std::max(a.weight, weight);
        return;
      }
    alts.push_back({phrase, weight});
  }

 private:
  const std::function<bool(const std::string&)>& knows_;
  std::vector<std::string>* skipped_;
  std::set<std::string> seen_skips_;
};

std::string rule(const std::string& name, const std::vector<Alt>& alts) {
  std::ostringstream out;
  out << "<" << name << "> = ";
  if (alts.empty()) {
    out << "<VOID>;\n";
    return out.str();
  }
  const bool weighted = std::any_of(alts.begin(), alts.end(),
                                    [&](const Alt& a) { return a.weight != alts[0].weight; });
  for (std::size_t i = 0; i < alts.size(); ++i) {
    if (i) out << " | ";
    if (weighted) out << "/" << alts[i].weight << "/ ";
    out << alts[i].phrase;
  }
  out << ";\n";
  return out.str();
}

bool contains(const std::vector<std::string>& list, const std::string& value) {
  return std::find(list.begin(), list.end(), value) != list.end();
}

}  // namespace

Grammar build_grammar(const Lexicon& lexicon, const Vocabulary& scene,
                      const std::function<bool(const std::string&)>& knows,
                      const GrammarOptions& options) {
  Grammar g;
  Builder b(knows, &g.skipped);
  const double w = options.scene_weight;
  auto weight_of = [&](const std::vector<std::string>& in_scene, const std::string& value) {
    return contains(in_scene, value) ? w : 1.0;
  };
  auto words = [&](WordClass c, const std::vector<std::string>* in_scene = nullptr,
                   bool plurals = false) {
    std::vector<Alt> alts;
    for (const LexEntry& e : lexicon.entries(c)) {
      const double weight = in_scene ? weight_of(*in_scene, e.value) : 1.0;
      b.add(alts, e.surface, weight);
      if (plurals) b.add(alts, lexicon.plural(e.surface), weight);
    }
    return alts;
  };

  std::vector<Alt> names = words(WordClass::Object, &scene.scene_objects, true);
  for (const Alt& a : words(WordClass::Category, nullptr, true)) b.add(names, a.phrase);
  const std::vector<Alt> colours = words(WordClass::Colour, &scene.scene_colours);
  const std::vector<Alt> containers = words(WordClass::Container, &scene.destinations, true);
  const std::vector<Alt> locations = words(WordClass::Location, &scene.locations);

  std::ostringstream j;
  j << "#JSGF V1.0;\n\ngrammar sortcell;\n\n";
  std::vector<Alt> polite;
  for (const LexEntry& e : lexicon.entries(WordClass::Drop))
    if (contains(options.polite, e.surface)) b.add(polite, e.surface);
  // An optional empty rule would block every path: leave politeness out then.
  j << (polite.empty() ? "public <utterance> = <command>;\n"
                       : "public <utterance> = [<polite>] <command> [<polite>];\n");
  // Whole commands first; fragments answer the cell's questions ("in the left basket").
  // PocketSphinx (5prealpha) turns an alternative that is a rule reference into
  // a null transition without its weight: these weights change nothing (the
  // development set decoded bit-identically with all of them 1). Word weights
  // (the scene's, below) do count.
  j << "<command> = /10/ <sort> | /1/ <destination> | /1/ <object> | /3/ <stop> | /3/ <status>"
       " | /1/ <forget> | /1/ <list>;\n";
  // Object and destination in either order, the verb may be left out of an answer.
  j << "<sort> = <verb> <object> [<destination>] | <verb> <destination> <object>"
       " | <object> <destination>;\n";
  // No "on the table" after the object: rare in commands, and its surface nouns
  // (lid, lamp, led ...) took the place of "left" in spoken commands.
  j << "<object> = [<quantity>] [the] [<number>] [<adjectives>] <name>;\n";
  j << "<adjectives> = <size> [<colour>] | <colour> [<size>];\n";
  // "in the left basket", "in the basket on the left", "on the left hand side", "to the left".
  j << "<destination> = <dest_marker> [the] <place>;\n";
  j << "<place> = <location> [<locality>] [<container>]"
       " | <container> [<dest_marker> the <location> [<locality>]];\n";
  j << "<forget> = <forget_verb> [<quantity>] [the] [<rule>];\n";
  j << "<list> = <list_verb> [<quantity>] [the] <rule>;\n";

  j << rule("verb", words(WordClass::PlaceVerb));
  j << rule("name", names);
  j << rule("colour", colours);
  j << rule("size", words(WordClass::Size));
  j << rule("container", containers);
  j << rule("location", locations);
  j << rule("locality", words(WordClass::LocalityNoun));
  std::vector<Alt> quantities = words(WordClass::Quantity);
  j << rule("quantity", quantities);
  j << rule("number", words(WordClass::Number));
  j << rule("dest_marker", words(WordClass::DestMarker));
  j << rule("forget_verb", words(WordClass::ForgetVerb));
  j << rule("list_verb", words(WordClass::ListVerb));
  j << rule("rule", words(WordClass::RuleNoun, nullptr, true));
  j << rule("stop", words(WordClass::Stop));
  j << rule("status", words(WordClass::Status));
  if (!polite.empty()) j << rule("polite", polite);
  g.jsgf = j.str();
  return g;
}

}  // namespace sortcell::speech
