// Syntax pre-processing, the syntax tree and semantic analysis.
#include "sortcell/understanding/understanding.hpp"

#include <algorithm>

#include "lexical.hpp"
#include "text.hpp"

namespace sortcell::understanding {

Viewpoint viewpoint_from_string(std::string_view name) {
  return name == "operator" ? Viewpoint::Operator : Viewpoint::Robot;
}

std::string swap_side(const std::string& location, Viewpoint viewpoint) {
  if (viewpoint != Viewpoint::Operator) return location;
  if (location == "left") return "right";
  if (location == "right") return "left";
  return location;
}

Result<Understanding> Understanding::load(const std::filesystem::path& dir) {
  Understanding u;
  for (const char* language : {"en", "zh"}) {
    const auto path = dir / (std::string(language) + ".yaml");
    auto lexicon = load_lexicon(path);
    if (!lexicon) return lexicon.error();
    if (lexicon->language() != language)
      return make_error(Diagnostic{
          path.string(), 0, 0,
          "the file says 'language: " + lexicon->language() + "', expected '" + language + "'"}
                            .format());
    u.lexicons_.emplace(language, std::move(*lexicon));
  }
  u.en_spelling_ = std::make_shared<const SpellIndex>(u.lexicons_.at("en"));
  return u;
}

const Lexicon& Understanding::lexicon(const std::string& language) const {
  auto it = lexicons_.find(language);
  return it != lexicons_.end() ? it->second : lexicons_.at("en");
}

namespace {

std::string pick_language(std::string_view text, const std::string& lang) {
  if (lang == "en" || lang == "zh") return lang;
  for (char32_t c : decode_utf8(text))
    if (is_cjk(c)) return "zh";
  return "en";
}

bool is_head(WordClass c) {
  return c == WordClass::Object || c == WordClass::Category || c == WordClass::Container ||
         c == WordClass::LocalityNoun || c == WordClass::Surface || c == WordClass::Pronoun;
}

bool is_modifier(WordClass c) {
  return c == WordClass::Quantity || c == WordClass::Number || c == WordClass::Ordinal ||
         c == WordClass::Colour || c == WordClass::Size || c == WordClass::Location;
}

bool has_reading(const Token& t, WordClass c) {
  return std::any_of(t.readings.begin(), t.readings.end(),
                     [&](const LexEntry& e) { return e.word_class == c; });
}

void choose_reading(Token& t, WordClass c) {
  auto it = std::find_if(t.readings.begin(), t.readings.end(),
                         [&](const LexEntry& e) { return e.word_class == c; });
  if (it == t.readings.end()) return;
  std::rotate(t.readings.begin(), it, it + 1);
  t.word_class = t.readings.front().word_class;
  t.value = t.readings.front().value;
  t.category = t.readings.front().category;
}

// A noun phrase while it is being built.
struct Phrase {
  std::vector<const Token*> modifiers;
  const Token* head = nullptr;
  const Token* unknown_head = nullptr;  // an unknown word in a noun's place
  const Token* marker = nullptr;        // the preposition before it
  bool postposition = false;            // closed by 里/上 (Chinese)
  int describes = -1;  // a relative clause's phrase: the index of the phrase it describes
  std::string role;

  bool empty() const { return modifiers.empty() && !head && !unknown_head; }
  bool has(WordClass c) const {
    return std::any_of(modifiers.begin(), modifiers.end(),
                       [&](const Token* t) { return t->word_class == c; });
  }
  std::optional<std::string> first(WordClass c) const {
    for (const Token* t : modifiers)
      if (t->word_class == c) return t->value;
    return std::nullopt;
  }
  WordClass marker_class() const { return marker ? marker->word_class : WordClass::Drop; }
  std::optional<WordClass> head_class() const {
    if (head) return head->word_class;
    if (unknown_head) return WordClass::Object;
    return std::nullopt;
  }
  bool plural() const {
    return head &&
           (head->plural || (head->word_class == WordClass::Pronoun && head->value == "plural"));
  }
  // No noun, and modifiers of these classes only.
  bool only(std::initializer_list<WordClass> classes) const {
    return !head && !unknown_head && !modifiers.empty() &&
           std::all_of(modifiers.begin(), modifiers.end(), [&](const Token* t) {
             return std::find(classes.begin(), classes.end(), t->word_class) != classes.end();
           });
  }
};

const char* modifier_kind(WordClass c) {
  switch (c) {
    case WordClass::Colour:
      return "colour";
    case WordClass::Size:
      return "size";
    case WordClass::Quantity:
      return "quantity";
    case WordClass::Number:
      return "number";
    case WordClass::Ordinal:
      return "ordinal";
    case WordClass::Location:
      return "locality";
    default:
      return "modifier";
  }
}

// An unknown English word used as a noun: its likely singular.
std::string unknown_lemma(const Token& t) {
  std::string w = t.surface;
  if (w.size() > 4 && w.compare(w.size() - 3, 3, "ies") == 0)
    return w.substr(0, w.size() - 3) + "y";
  if (w.size() > 3 && w.back() == 's' && w[w.size() - 2] != 's') w.pop_back();
  return w;
}

bool alphabetic(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return c >= 'a' && c <= 'z'; });
}

std::optional<int> quantity_of(const Phrase& p) {
  for (const Token* t : p.modifiers) {
    if (t->word_class == WordClass::Number) {
      return std::stoi(t->value);
    }
    if (t->word_class == WordClass::Quantity && t->value == "all") return kQuantityAll;
  }
  for (const Token* t : p.modifiers) {
    if (t->word_class != WordClass::Quantity) continue;
    if (t->value == "one") return 1;
    if (t->value == "definite") return p.plural() ? kQuantityAll : 1;
    // "those": all of them, also with no noun ("those that are red"); a singular noun
    // after it ("those plum", a slip of the tongue or of the decoder) is still one.
    if (t->value == "plural") return p.plural() || !p.head ? kQuantityAll : 1;
  }
  if (p.plural()) return kQuantityAll;
  return std::nullopt;
}

}  // namespace

std::vector<Token> Understanding::tokenise(std::string_view text,
                                           const std::string& language) const {
  if (language == "zh")
    return lex_chinese(text, lexicon("zh"), lexicon("en"), *en_spelling_, nullptr);
  return lex_english(text, lexicon("en"), *en_spelling_, nullptr);
}

namespace {

const Token* next_known_token(const std::vector<Token>& kept, std::size_t k) {
  for (std::size_t j = k + 1; j < kept.size(); ++j)
    if (kept[j].known) return &kept[j];
  return nullptr;
}

struct ClauseAnalysis {
  Command command;
  std::vector<ObjectSpec> also;  // further objects for the same destination
  SyntaxTree tree;
  std::vector<std::string> notes;
  std::string negation;
};

// "put the apples on the left and the pears on the right" holds two commands. A
// conjunction or a comma ends a clause where the words before it name an object and a
// place, and the words after it describe an object and name a place. A place in a
// relative clause ("the apple that is on the left and the pear ...") may be where the
// object lies, so it does not count.
std::vector<std::pair<std::size_t, std::size_t>> clauses(const std::vector<Token>& kept) {
  auto is = [](const Token& t, std::initializer_list<WordClass> classes) {
    return t.known && std::find(classes.begin(), classes.end(), t.word_class) != classes.end();
  };
  auto place = [&](const Token& t) {
    return is(t, {WordClass::Location, WordClass::Container, WordClass::LocalityNoun});
  };
  auto names = [&](const Token& t) { return is(t, {WordClass::Object, WordClass::Category}); };
  auto describes = [&](const Token& t) {
    return names(t) || is(t, {WordClass::Pronoun, WordClass::Colour, WordClass::Size});
  };
  auto holds = [&](std::size_t begin, std::size_t end, auto&& test) {
    return std::any_of(kept.begin() + static_cast<std::ptrdiff_t>(begin),
                       kept.begin() + static_cast<std::ptrdiff_t>(end), test);
  };
  // A place outside relative clauses, whose first phrase ends at the next marker or verb.
  auto own_place = [&](std::size_t begin, std::size_t end) {
    bool relative = false, started = false;
    for (std::size_t k = begin; k < end; ++k) {
      const Token& t = kept[k];
      const bool opens = is(t, {WordClass::DestMarker, WordClass::SourceMarker,
                                WordClass::PlaceVerb, WordClass::OtherVerb});
      if (is(t, {WordClass::Relative})) {
        relative = true, started = false;
        continue;
      }
      if (relative && started && opens) relative = false;
      if (relative) started = started || !opens;
      if (!relative && place(t)) return true;
    }
    return false;
  };
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t begin = 0;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Token& t = kept[k];
    if (!(t.boundary || is(t, {WordClass::Conjunction}))) continue;
    // "the apples on the left, sorry, the pears": one clause, corrected.
    const Token* after = next_known_token(kept, k);
    const Token* before = nullptr;
    for (std::size_t j = k; j-- > begin && !before;)
      if (kept[j].known && !kept[j].boundary) before = &kept[j];
    if ((after && is(*after, {WordClass::Correction})) ||
        (before && is(*before, {WordClass::Correction})))
      continue;
    if (holds(begin, k, names) && own_place(begin, k) && holds(k + 1, kept.size(), describes) &&
        holds(k + 1, kept.size(), place)) {
      out.emplace_back(begin, k);
      begin = k + 1;
    }
  }
  out.emplace_back(begin, kept.size());
  return out;
}

// The words of tokens [begin, end), for a rule's text.
std::string clause_text(const std::vector<Token>& tokens, std::size_t begin, std::size_t end,
                        const std::string& language) {
  std::string out;
  for (std::size_t i = begin; i < end; ++i) {
    if (tokens[i].boundary) continue;
    if (!out.empty() && language != "zh") out += ' ';
    out += tokens[i].surface;
  }
  return out;
}

// The command of one clause: its phrases, their roles, the intent.
ClauseAnalysis analyse_clause(const std::vector<Token>& kept, const std::string& language,
                              Viewpoint viewpoint) {
  ClauseAnalysis out;
  Command& cmd = out.command;
  cmd.language = language;
  auto next_known = [&](std::size_t k) { return next_known_token(kept, k); };
  auto any = [&](WordClass c, const char* value = nullptr) {
    return std::any_of(kept.begin(), kept.end(), [&](const Token& t) {
      return t.known && t.word_class == c && (!value || t.value == value);
    });
  };

  // Intents besides sorting.
  const bool rule_noun = any(WordClass::RuleNoun);
  if (any(WordClass::Stop)) {
    cmd.intent = Intent::Stop;
  } else if (any(WordClass::ForgetVerb, "rules") || (rule_noun && any(WordClass::ForgetVerb))) {
    cmd.intent = Intent::ForgetRules;
    if (!any(WordClass::Quantity, "all")) {
      for (std::size_t k = 0; k < kept.size(); ++k) {
        const Token& t = kept[k];
        const Token* next = k + 1 < kept.size() ? &kept[k + 1] : nullptr;
        const bool numbered = next && next->word_class == WordClass::Number;
        if (t.word_class == WordClass::Ordinal && !t.value.empty()) {
          cmd.rule_index = std::stoi(t.value);
        } else if ((t.word_class == WordClass::Ordinal || t.word_class == WordClass::RuleNoun) &&
                   numbered) {
          cmd.rule_index = std::stoi(next->value);
        }
        if (cmd.rule_index) break;
      }
    }
  } else if (any(WordClass::ListVerb, "rules") || (rule_noun && !any(WordClass::PlaceVerb))) {
    cmd.intent = Intent::ListRules;
  } else if (any(WordClass::Status)) {
    cmd.intent = Intent::Status;
  }

  // Noun phrases: modifiers up to a head noun; prepositions mark the next phrase.
  std::vector<Phrase> phrases;
  Phrase cur;
  const Token* pending = nullptr;
  const Token* verb = nullptr;
  std::vector<const Token*> other_verbs;
  const Token* last_verb = nullptr;  // the action a chain of verbs ends in
  int described = -1;                // after "that are": the phrase the next one describes
  std::size_t corrected_from = 0;    // after "sorry": the first phrase that corrects
  auto close = [&] {
    if (!cur.empty()) {
      if (described >= 0 && !cur.marker && cur.only({WordClass::Colour, WordClass::Size})) {
        // "the apples that are red": the colour belongs to the apples.
        auto& into = phrases[static_cast<std::size_t>(described)].modifiers;
        into.insert(into.end(), cur.modifiers.begin(), cur.modifiers.end());
      } else {
        cur.describes = described;
        phrases.push_back(cur);
      }
      described = -1;
    }
    cur = Phrase{};
  };
  auto start = [&] {
    if (cur.empty()) {
      cur.marker = pending;
      pending = nullptr;
    }
  };
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Token& t = kept[k];
    if (!t.known) {
      // An unknown word where a noun belongs ("the red kiwano in ...") is kept as a noun.
      const Token* next = next_known(k);
      // A location after it is not its modifier ("slide the star right of the cube").
      const bool noun_place = !cur.head && !cur.unknown_head && !cur.modifiers.empty() &&
                              (!next || next->boundary || next->word_class == WordClass::Location ||
                               !(is_head(next->word_class) || is_modifier(next->word_class)));
      if (cmd.language == "en" && noun_place && alphabetic(t.surface)) {
        cur.unknown_head = &t;
        close();
      }
      continue;
    }
    // "black and blue sneakers": a conjunction between modifiers keeps the phrase open;
    // a place ("on the left and pears on the right") is complete before a noun.
    if (t.word_class == WordClass::Conjunction && !cur.head && !cur.unknown_head &&
        !cur.modifiers.empty()) {
      const Token* next = next_known(k);
      const bool place = cur.marker && cur.has(WordClass::Location);
      if (next && !next->boundary &&
          (is_modifier(next->word_class) || (is_head(next->word_class) && !place)))
        continue;
    }
    // "two of the apples": a partitive "of" after a count belongs to its phrase.
    if (t.word_class == WordClass::SourceMarker && t.surface == "of" &&
        cur.only({WordClass::Quantity, WordClass::Number}))
      continue;
    if (t.boundary || t.word_class == WordClass::Conjunction) {
      close();
      if (t.boundary) pending = nullptr, described = -1;
      continue;
    }
    switch (t.word_class) {
      case WordClass::Relative:
        close();
        described = phrases.empty() ? -1 : static_cast<int>(phrases.size()) - 1;
        break;
      case WordClass::Correction:
        close();
        described = -1;
        corrected_from = phrases.size();
        break;
      case WordClass::DestMarker:
      case WordClass::SourceMarker:
      case WordClass::ObjectMarker:
        close();
        pending = &t;
        break;
      case WordClass::Postposition:
        if (!cur.empty()) {
          cur.postposition = true;
          close();
        } else if (!phrases.empty()) {
          phrases.back().postposition = true;
        }
        break;
      case WordClass::PlaceVerb:
      case WordClass::ForgetVerb:
      case WordClass::OtherVerb:
        close();
        described = -1;
        if (t.word_class == WordClass::OtherVerb) {
          other_verbs.push_back(&t);
        } else if (!verb) {
          verb = &t;
        }
        last_verb = &t;
        break;
      default:
        if (is_modifier(t.word_class)) {
          // "push left the blue block": a determiner after a location starts a new phrase.
          const bool determiner =
              t.word_class == WordClass::Quantity || t.word_class == WordClass::Number;
          if (cur.head || cur.unknown_head || (determiner && cur.has(WordClass::Location))) close();
          start();
          cur.modifiers.push_back(&t);
        } else if (is_head(t.word_class)) {
          if (cur.head || cur.unknown_head) close();
          start();
          cur.head = &t;
        } else {
          close();  // list verbs, rule nouns, status words: not part of a noun phrase
        }
    }
  }
  close();

  // Roles of the phrases.
  for (Phrase& p : phrases) {
    const auto hc = p.head_class();
    const bool to = p.marker_class() == WordClass::DestMarker || p.postposition;
    const bool described = p.has(WordClass::Colour) || p.has(WordClass::Size);
    if (p.marker_class() == WordClass::SourceMarker || hc == WordClass::Surface) {
      p.role = "source";
    } else if (hc == WordClass::Container) {
      p.role = p.marker_class() == WordClass::ObjectMarker ? "object" : "destination";
    } else if (hc == WordClass::LocalityNoun || (!hc && p.has(WordClass::Location) && !described)) {
      p.role = "destination";
    } else if (to && (hc == WordClass::Object || hc == WordClass::Category)) {
      p.role = "destination";  // a thing named as the destination: not a container
    } else if (hc == WordClass::Object || hc == WordClass::Category) {
      p.role = "object";
    } else if (described) {
      p.role = to ? "destination" : "object";  // "the red ones"
    } else {
      p.role = "other";  // pronouns, dangling quantities ("都")
    }
  }
  // "to the right side of the green cube": the object after "of" is the location's reference.
  for (std::size_t k = 1; k < phrases.size(); ++k) {
    Phrase& p = phrases[k];
    const Phrase& before = phrases[k - 1];
    const auto hc = p.head_class();
    const bool of = p.marker && p.marker->surface == "of";
    if (of && before.role == "destination" && before.head_class() != WordClass::Container &&
        (hc == WordClass::Object || hc == WordClass::Category))
      p.role = "reference";
  }
  // "the apple that is on the left into the right basket": a place in a relative clause
  // about the object says where it lies when another phrase says where it goes (not
  // "on the left" after "in the basket", which places the basket).
  for (std::size_t k = 0; k < phrases.size(); ++k) {
    Phrase& p = phrases[k];
    if (p.describes < 0 || p.role != "destination" ||
        phrases[static_cast<std::size_t>(p.describes)].role != "object")
      continue;
    const bool container = p.head_class() == WordClass::Container;
    bool elsewhere = false;
    for (std::size_t j = 0; j < phrases.size(); ++j)
      elsewhere = elsewhere || (j != k && phrases[j].role == "destination" &&
                                !(container && j == k + 1 && !phrases[j].head_class()));
    if (!elsewhere) continue;
    p.role = "locality";
    out.notes.push_back("the location of the object to sort is not used");
  }
  // "on the left, sorry, on the right": a corrected object or destination is dropped.
  for (const char* role : {"object", "destination"}) {
    const bool corrected =
        std::any_of(phrases.begin() + static_cast<std::ptrdiff_t>(corrected_from), phrases.end(),
                    [&](const Phrase& p) { return p.role == role; });
    if (!corrected) continue;
    for (std::size_t k = 0; k < corrected_from; ++k)
      if (phrases[k].role == role) phrases[k].role = "corrected";
  }
  auto find_role = [&](const char* role) -> Phrase* {
    for (Phrase& p : phrases)
      if (p.role == role) return &p;
    return nullptr;
  };
  // "put the box in the basket": of two containers, the unmarked one is the object.
  if (!find_role("object")) {
    const auto destinations = std::count_if(
        phrases.begin(), phrases.end(), [](const Phrase& p) { return p.role == "destination"; });
    for (Phrase& p : phrases) {
      if (destinations > 1 && p.role == "destination" && p.head_class() == WordClass::Container &&
          !p.marker && !p.postposition) {
        p.role = "object";
        break;
      }
    }
  }

  auto object_of = [&](const Phrase& p) {
    std::vector<ObjectSpec> specs(1);
    ObjectSpec& spec = specs.front();
    if (p.head && p.head->word_class != WordClass::Pronoun) {  // a pronoun names nothing
      spec.name = p.head->value;
    } else if (p.unknown_head) {
      spec.name = unknown_lemma(*p.unknown_head);
      out.notes.push_back("'" + p.unknown_head->surface + "' is not a known object");
    }
    spec.colour = p.first(WordClass::Colour);
    spec.size = p.first(WordClass::Size);
    spec.quantity = quantity_of(p);
    if (p.has(WordClass::Location))
      out.notes.push_back("the location of the object to sort is not used");
    // "the red and the green apples": one object each colour (or size).
    for (const Token* t : p.modifiers) {
      const bool colour = t->word_class == WordClass::Colour;
      if (!colour && t->word_class != WordClass::Size) continue;
      const bool named = std::any_of(specs.begin(), specs.end(), [&](const ObjectSpec& o) {
        return (colour ? o.colour : o.size) == t->value;
      });
      if (named) continue;
      ObjectSpec other = specs.front();
      (colour ? other.colour : other.size) = t->value;
      specs.push_back(std::move(other));
    }
    return specs;
  };
  Phrase* object = find_role("object");
  Phrase* destination = find_role("destination");
  // "put the apples and the pears on the left": one command each, to one place.
  for (Phrase& p : phrases) {
    if (p.role != "object") continue;
    auto specs = object_of(p);
    auto first = specs.begin();
    if (&p == object) cmd.object = *first++;
    out.also.insert(out.also.end(), first, specs.end());
  }
  // A quantity standing alone ("红苹果都放到...", "香蕉和梨都...") counts for the objects.
  for (const Phrase& p : phrases) {
    if (p.role != "other" || p.head || !object) continue;
    const auto standing = quantity_of(p);
    if (!cmd.object.quantity) cmd.object.quantity = standing;
    for (ObjectSpec& spec : out.also)
      if (!spec.quantity) spec.quantity = standing;
  }
  if (destination) {
    if (destination->head && destination->head->word_class != WordClass::LocalityNoun)
      cmd.destination.name = destination->head->value;
    if (destination->unknown_head) cmd.destination.name = unknown_lemma(*destination->unknown_head);
    cmd.destination.location = destination->first(WordClass::Location);
    // "the basket on the left": the location may come in a phrase of its own.
    for (const Phrase& p : phrases)
      if (!cmd.destination.location && p.role == "destination")
        cmd.destination.location = p.first(WordClass::Location);
    if (const Phrase* reference = find_role("reference"); reference && !cmd.destination.name) {
      cmd.destination.name =
          reference->head ? reference->head->value : unknown_lemma(*reference->unknown_head);
      out.notes.push_back("the destination is given relative to '" + *cmd.destination.name + "'");
    }
    if (destination->has(WordClass::Colour))
      out.notes.push_back("the colour of the destination is not used");
    if (cmd.destination.location)
      cmd.destination.location = swap_side(*cmd.destination.location, viewpoint);
  }
  if (cmd.intent == Intent::Unknown) {
    // "grasp the block and rotate it left": the last action decides.
    const bool placing = verb != nullptr && last_verb->word_class != WordClass::OtherVerb;
    // Without a verb, an unknown word alone is not evidence of a command ("what is the weather").
    const bool guessed = object && !object->head && !destination;
    if (placing || (other_verbs.empty() && !guessed && (object || destination))) {
      cmd.intent = Intent::Sort;
    } else if (!other_verbs.empty()) {
      out.notes.push_back("'" + other_verbs.back()->surface + "' is not an action of this cell");
    }
  }
  if (cmd.intent == Intent::Sort) {
    const auto negation = std::find_if(kept.begin(), kept.end(), [](const Token& t) {
      return t.known && t.word_class == WordClass::Negation;
    });
    if (negation != kept.end()) {
      // Sorting what the user excluded would do the opposite of what was asked.
      cmd.intent = Intent::Unknown;
      out.negation = negation->surface;
      out.notes.push_back("'" + negation->surface +
                          "': a rule names the objects to sort and cannot exclude any");
    }
  }
  if (cmd.intent != Intent::Sort) {
    cmd.object = {};
    cmd.destination = {};
  }

  // The syntax tree: the verb as root, noun phrases as its children.
  out.tree.kind = "command";
  if (verb) {
    out.tree.word = verb->surface;
    out.tree.value = verb->value;
  }
  for (const Token* v : other_verbs)
    out.tree.children.push_back({"verb", "other", v->surface, v->value, {}});
  for (const Phrase& p : phrases) {
    SyntaxNode np{"np", p.role, "", "", {}};
    if (p.head) np.word = p.head->surface, np.value = p.head->value;
    if (p.unknown_head)
      np.word = p.unknown_head->surface, np.value = unknown_lemma(*p.unknown_head);
    if (p.marker)
      np.children.push_back({"marker", to_string(p.marker->word_class), p.marker->surface, "", {}});
    for (const Token* m : p.modifiers)
      np.children.push_back({modifier_kind(m->word_class), "", m->surface, m->value, {}});
    out.tree.children.push_back(std::move(np));
  }
  return out;
}

}  // namespace

Analysis Understanding::analyse(std::string_view text, std::string lang,
                                Viewpoint viewpoint) const {
  Analysis a;
  const std::string language = pick_language(text, lang);
  a.tokens = language == "zh"
                 ? lex_chinese(text, lexicon("zh"), lexicon("en"), *en_spelling_, &a.corrected)
                 : lex_english(text, lexicon("en"), *en_spelling_, &a.corrected);

  // Syntax pre-processing: drop irrelevant modifiers; classifiers belong to their number.
  std::vector<Token> kept;
  std::vector<std::size_t> origin;  // kept[i] is a.tokens[origin[i]]
  for (std::size_t i = 0; i < a.tokens.size(); ++i) {
    const Token& t = a.tokens[i];
    if (!t.known) {
      a.unknown.push_back(t.surface);
    } else if (t.word_class == WordClass::Drop && !t.boundary) {
      a.dropped.push_back(t.surface);
      continue;
    } else if (t.word_class == WordClass::Classifier && !t.boundary) {
      continue;
    }
    kept.push_back(t);
    origin.push_back(i);
  }
  // "orange" is a colour when it modifies a noun, else the fruit.
  for (std::size_t k = 0; k < kept.size(); ++k) {
    Token& t = kept[k];
    if (!(has_reading(t, WordClass::Colour) && has_reading(t, WordClass::Object))) continue;
    const Token* next = next_known_token(kept, k);
    const bool modifies = next && !next->boundary &&
                          (is_head(next->word_class) || next->word_class == WordClass::Colour ||
                           next->word_class == WordClass::Size);
    choose_reading(t, modifies ? WordClass::Colour : WordClass::Object);
  }

  const auto spans = clauses(kept);
  std::vector<Command> found;
  std::optional<std::string> named;  // the last object named: "the green ones" are of it
  auto add = [&](Command cmd) {
    if (cmd.intent == Intent::Sort) {
      if (!cmd.object.name) cmd.object.name = named;
      named = cmd.object.name;
    }
    cmd.complete = cmd.intent == Intent::Sort && cmd.object.name && cmd.destination.location;
    found.push_back(std::move(cmd));
  };
  for (std::size_t c = 0; c < spans.size(); ++c) {
    const auto [begin, end] = spans[c];
    ClauseAnalysis clause =
        analyse_clause(std::vector<Token>(kept.begin() + static_cast<std::ptrdiff_t>(begin),
                                          kept.begin() + static_cast<std::ptrdiff_t>(end)),
                       language, viewpoint);
    clause.command.text =
        spans.size() == 1
            ? std::string(text)
            : clause_text(a.tokens, origin[begin],
                          end < origin.size() ? origin[end] : a.tokens.size(), language);
    a.notes.insert(a.notes.end(), clause.notes.begin(), clause.notes.end());
    if (a.negation.empty()) a.negation = clause.negation;
    if (c == 0) a.tree = std::move(clause.tree);
    add(clause.command);
    if (clause.command.intent != Intent::Sort) continue;
    for (ObjectSpec& spec : clause.also) {
      Command more = clause.command;
      more.object = std::move(spec);
      add(std::move(more));
    }
  }
  a.command = std::move(found.front());
  a.then.assign(std::make_move_iterator(found.begin() + 1), std::make_move_iterator(found.end()));
  return a;
}

Command Understanding::understand(std::string_view text, std::string lang,
                                  Viewpoint viewpoint) const {
  return analyse(text, std::move(lang), viewpoint).command;
}

std::vector<Command> commands(const Analysis& analysis) {
  std::vector<Command> out{analysis.command};
  out.insert(out.end(), analysis.then.begin(), analysis.then.end());
  return out;
}

std::vector<Command> Understanding::understand_all(std::string_view text, std::string lang,
                                                   Viewpoint viewpoint) const {
  return commands(analyse(text, std::move(lang), viewpoint));
}

SyntaxTree Understanding::tree(std::string_view text, std::string lang) const {
  return analyse(text, std::move(lang)).tree;
}

}  // namespace sortcell::understanding
