#include "sortcell/understanding/lexicon.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <set>
#include <unordered_map>

#include "text.hpp"

namespace sortcell::understanding {

const char* to_string(WordClass c) {
  switch (c) {
    case WordClass::Object:
      return "object";
    case WordClass::Category:
      return "category";
    case WordClass::Container:
      return "container";
    case WordClass::Colour:
      return "colour";
    case WordClass::Size:
      return "size";
    case WordClass::Location:
      return "location";
    case WordClass::LocalityNoun:
      return "locality_noun";
    case WordClass::Surface:
      return "surface";
    case WordClass::Quantity:
      return "quantity";
    case WordClass::Number:
      return "number";
    case WordClass::Ordinal:
      return "ordinal";
    case WordClass::Classifier:
      return "classifier";
    case WordClass::PlaceVerb:
      return "place_verb";
    case WordClass::OtherVerb:
      return "other_verb";
    case WordClass::ForgetVerb:
      return "forget_verb";
    case WordClass::ListVerb:
      return "list_verb";
    case WordClass::RuleNoun:
      return "rule_noun";
    case WordClass::Stop:
      return "stop";
    case WordClass::Status:
      return "status";
    case WordClass::DestMarker:
      return "destination_marker";
    case WordClass::SourceMarker:
      return "source_marker";
    case WordClass::ObjectMarker:
      return "object_marker";
    case WordClass::Postposition:
      return "postposition";
    case WordClass::Conjunction:
      return "conjunction";
    case WordClass::Pronoun:
      return "pronoun";
    case WordClass::Relative:
      return "relative";
    case WordClass::Negation:
      return "negation";
    case WordClass::Correction:
      return "correction";
    case WordClass::Drop:
      return "drop";
  }
  return "?";
}

Lexicon::Lexicon(std::string language, std::vector<LexEntry> entries,
                 std::unordered_map<std::string, std::string> irregular_plurals)
    : language_(std::move(language)),
      entries_(std::move(entries)),
      plurals_(std::move(irregular_plurals)) {
  const bool chinese = language_ == "zh";
  for (const auto& [singular, plural] : plurals_) singulars_[plural] = singular;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& surface = entries_[i].surface;
    index_.emplace(surface, i);
    const std::size_t length = chinese ? utf8_length(surface) : split_words(surface).size();
    max_phrase_length_ = std::max(max_phrase_length_, length);
  }
}

std::vector<LexEntry> Lexicon::entries(WordClass word_class) const {
  std::vector<LexEntry> out;
  for (const auto& e : entries_)
    if (e.word_class == word_class) out.push_back(e);
  return out;
}

std::vector<const LexEntry*> Lexicon::find(std::string_view surface) const {
  std::vector<const LexEntry*> out;
  auto [begin, end] = index_.equal_range(std::string(surface));
  for (auto it = begin; it != end; ++it) out.push_back(&entries_[it->second]);
  // equal_range order is unspecified: keep file order, so the first listed class wins ties.
  std::sort(out.begin(), out.end());
  return out;
}

std::string Lexicon::plural(std::string_view lemma) const {
  const std::string word(lemma);
  if (auto it = plurals_.find(word); it != plurals_.end()) return it->second;
  if (language_ != "en" || word.empty()) return word;
  // Multi-word surfaces inflect their last word ("star fruit" -> "star fruits").
  auto ends = [&](std::string_view s) {
    return word.size() >= s.size() && word.compare(word.size() - s.size(), s.size(), s) == 0;
  };
  auto vowel = [](char c) { return std::string_view("aeiou").find(c) != std::string_view::npos; };
  if (ends("s") || ends("x") || ends("z") || ends("ch") || ends("sh")) return word + "es";
  if (word.size() > 1 && word.back() == 'y' && !vowel(word[word.size() - 2]))
    return word.substr(0, word.size() - 1) + "ies";
  if (ends("o") && word.size() > 2 && !vowel(word[word.size() - 2]) && word != "kilo")
    return word + "es";  // tomato, mango -> tomatoes, mangoes
  return word + "s";
}

std::string Lexicon::word_for(WordClass word_class, std::string_view value) const {
  for (const auto& e : entries_)
    if (e.word_class == word_class && e.value == value) return e.surface;
  return std::string(value);
}

std::vector<std::string> Lexicon::singular_candidates(std::string_view word) const {
  std::vector<std::string> out;
  const std::string w(word);
  if (auto it = singulars_.find(w); it != singulars_.end()) out.push_back(it->second);
  if (language_ != "en") return out;
  auto ends = [&](std::string_view s) {
    return w.size() > s.size() + 1 && w.compare(w.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("ies")) out.push_back(w.substr(0, w.size() - 3) + "y");
  if (ends("ves")) {
    out.push_back(w.substr(0, w.size() - 3) + "f");
    out.push_back(w.substr(0, w.size() - 3) + "fe");
  }
  if (ends("es")) out.push_back(w.substr(0, w.size() - 2));
  if (ends("s") && !ends("ss")) out.push_back(w.substr(0, w.size() - 1));
  return out;
}

namespace {

struct Loader {
  std::string file;
  std::vector<Diagnostic> problems;
  std::vector<LexEntry> entries;
  bool chinese = false;

  void problem(const YAML::Node& node, const std::string& message) {
    const auto mark = node.Mark();
    problems.push_back({file, mark.line >= 0 ? mark.line + 1 : 0,
                        mark.column >= 0 ? mark.column + 1 : 0, message});
  }

  std::string normalise(const std::string& surface) const {
    return chinese ? surface : join_words(split_words(lower_ascii(surface)));
  }

  void add(const YAML::Node& word, WordClass c, const std::string& value,
           const std::string& category = {}) {
    if (!word.IsScalar() || word.Scalar().empty()) {
      problem(word, "expected a word (a non-empty string)");
      return;
    }
    const std::string surface = normalise(word.Scalar());
    if (surface.empty()) {
      problem(word, "'" + word.Scalar() + "' has no letters or digits");
      return;
    }
    entries.push_back({surface, c, value, category});
  }

  void words(const YAML::Node& list, WordClass c, const std::string& value,
             const std::string& category = {}) {
    if (!list.IsSequence()) {
      problem(list, "expected a list of words, e.g. [apple, apples]");
      return;
    }
    for (const auto& w : list) {
      // Lists without a canonical value (drop, surfaces, ...) use the word itself.
      const bool own_value = value.empty() && c != WordClass::Ordinal && w.IsScalar();
      add(w, c, own_value ? normalise(w.Scalar()) : value, category);
    }
  }

  // value: [words] maps (colours, containers, numbers, ...).
  void value_map(const YAML::Node& map, WordClass c) {
    if (!map.IsMap()) {
      problem(map, "expected a map of canonical values to word lists");
      return;
    }
    for (const auto& kv : map) words(kv.second, c, kv.first.Scalar());
  }

  // A map with fixed keys, each selecting a word class.
  void keyed(const YAML::Node& map, const std::vector<std::pair<std::string, WordClass>>& keys,
             const std::string& value = {}) {
    if (!map.IsMap()) {
      problem(map, "expected a map");
      return;
    }
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      bool found = false;
      for (const auto& [name, c] : keys) {
        if (name != key) continue;
        found = true;
        if (!kv.second.IsNull()) words(kv.second, c, value.empty() ? std::string() : value);
      }
      if (!found) {
        std::string expected;
        for (const auto& k : keys) expected += (expected.empty() ? "" : ", ") + k.first;
        problem(kv.first, "unknown key '" + key + "' (expected one of: " + expected + ")");
      }
    }
  }
};

}  // namespace

Result<Lexicon> load_lexicon(const std::filesystem::path& path) {
  Loader loader;
  loader.file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    return make_error(Diagnostic{loader.file, 0, 0, "cannot read the lexicon file"}.format());
  } catch (const YAML::ParserException& e) {
    return make_error(Diagnostic{loader.file, e.mark.line + 1, e.mark.column + 1, e.msg}.format());
  }
  if (!root.IsMap())
    return make_error(
        Diagnostic{loader.file, 1, 1, "expected a map with 'language' and word sections"}.format());

  std::string language;
  std::unordered_map<std::string, std::string> plurals;
  if (root["language"] && root["language"].IsScalar()) language = root["language"].Scalar();
  if (language.empty())
    return make_error(Diagnostic{loader.file, 1, 1, "missing 'language: en|zh'"}.format());
  loader.chinese = language == "zh";

  using C = WordClass;
  // The sections that are a map of values to word lists, and those that are one list.
  static const std::unordered_map<std::string, C> kValueMaps{
      {"categories", C::Category}, {"containers", C::Container}, {"colours", C::Colour},
      {"sizes", C::Size},          {"locations", C::Location},   {"quantities", C::Quantity},
      {"numbers", C::Number},      {"ordinals", C::Ordinal}};
  struct WordList {
    C word_class;
    std::string value;
  };
  static const std::unordered_map<std::string, WordList> kWordLists{
      {"locality_nouns", {C::LocalityNoun, ""}},
      {"surfaces", {C::Surface, ""}},
      {"classifiers", {C::Classifier, ""}},
      {"rule_nouns", {C::RuleNoun, "rule"}},
      {"conjunctions", {C::Conjunction, ""}},
      {"relatives", {C::Relative, ""}},
      {"negations", {C::Negation, ""}},
      {"corrections", {C::Correction, ""}},
      {"drop", {C::Drop, ""}}};
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& node = kv.second;
    if (key == "language") continue;
    if (const auto map = kValueMaps.find(key); map != kValueMaps.end()) {
      loader.value_map(node, map->second);
      continue;
    }
    if (const auto list = kWordLists.find(key); list != kWordLists.end()) {
      loader.words(node, list->second.word_class, list->second.value);
      continue;
    }
    if (key == "version") {
      if (!node.IsScalar() || node.Scalar() != "1")
        loader.problem(node, "unsupported lexicon version '" +
                                 (node.IsScalar() ? node.Scalar() : std::string("?")) +
                                 "' (expected 1)");
    } else if (key == "objects") {
      if (!node.IsMap()) {
        loader.problem(node, "expected categories, each a map of lemmas to word lists");
        continue;
      }
      for (const auto& category : node) {
        if (!category.second.IsMap()) {
          loader.problem(category.second, "expected a map of lemmas to word lists");
          continue;
        }
        for (const auto& lemma : category.second)
          loader.words(lemma.second, C::Object, lemma.first.Scalar(), category.first.Scalar());
      }
    } else if (key == "pronouns") {
      // A list (each pronoun singular), or singular / plural -> [words].
      if (node.IsMap()) {
        for (const auto& number : node) {
          const std::string n = number.first.Scalar();
          if (n == "singular" || n == "plural")
            loader.words(number.second, C::Pronoun, n);
          else
            loader.problem(number.first, "unknown key '" + n + "', expected singular or plural");
        }
      } else {
        loader.words(node, C::Pronoun, "singular");
      }
    } else if (key == "verbs") {
      loader.keyed(node, {{"place", C::PlaceVerb},
                          {"other", C::OtherVerb},
                          {"forget", C::ForgetVerb},
                          {"list", C::ListVerb}});
    } else if (key == "intents") {
      // forget/list phrases carry the value "rules": they need no rule noun.
      if (!node.IsMap()) {
        loader.problem(node, "expected a map of intents to phrase lists");
        continue;
      }
      for (const auto& intent : node) {
        const std::string name = intent.first.Scalar();
        if (name == "stop")
          loader.words(intent.second, C::Stop, "stop");
        else if (name == "status")
          loader.words(intent.second, C::Status, "status");
        else if (name == "forget")
          loader.words(intent.second, C::ForgetVerb, "rules");
        else if (name == "list")
          loader.words(intent.second, C::ListVerb, "rules");
        else
          loader.problem(intent.first,
                         "unknown intent '" + name + "' (expected stop, status, forget, list)");
      }
    } else if (key == "markers") {
      loader.keyed(node, {{"destination", C::DestMarker},
                          {"source", C::SourceMarker},
                          {"object", C::ObjectMarker},
                          {"postposition", C::Postposition}});
    } else if (key == "plurals") {
      if (!node.IsMap()) {
        loader.problem(node, "expected a map of singular to plural words");
        continue;
      }
      for (const auto& p : node)
        plurals[loader.normalise(p.first.Scalar())] = loader.normalise(p.second.Scalar());
    } else {
      loader.problem(kv.first, "unknown section '" + key + "'");
    }
  }
  // Values of verbs are their class, not the word: "put" and "place" are one verb.
  for (auto& e : loader.entries) {
    if (e.word_class == C::PlaceVerb) e.value = "place";
    if (e.word_class == C::OtherVerb) e.value = "other";
    if (e.word_class == C::ForgetVerb && e.value != "rules") e.value = "forget";
    if (e.word_class == C::ListVerb && e.value != "rules") e.value = "list";
  }
  if (!loader.problems.empty()) {
    std::string message;
    for (const auto& p : loader.problems) message += (message.empty() ? "" : "\n") + p.format();
    return make_error(message);
  }
  return Lexicon(language, std::move(loader.entries), std::move(plurals));
}

std::filesystem::path default_lexicon_dir() {
  if (const char* env = std::getenv("SORTCELL_LEXICON_DIR"); env && *env) return env;
#ifdef SORTCELL_SOURCE_LEXICON_DIR
  if (std::filesystem::exists(SORTCELL_SOURCE_LEXICON_DIR "/en.yaml"))
    return SORTCELL_SOURCE_LEXICON_DIR;
#endif
#ifdef SORTCELL_INSTALL_LEXICON_DIR
  return SORTCELL_INSTALL_LEXICON_DIR;
#else
  return "configs/lexicon";
#endif
}

}  // namespace sortcell::understanding
