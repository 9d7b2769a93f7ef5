#include "decoder.hpp"

#include <pocketsphinx.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <utility>

namespace sortcell::speech {
namespace {
constexpr const char* kGrammarSearch = "grammar";
constexpr const char* kLoopSearch = "loop";
// Frequent English words (function words, common verbs and nouns). With the
// grammar's own words they form the free word loop that rejection compares
// the grammar path against: speech outside the grammar finds better words here.
constexpr const char* kFillerWords[] = {
    "a",       "about",  "after",   "again",   "air",       "also",      "am",     "and",
    "any",     "are",    "as",      "ask",     "at",        "away",      "back",   "be",
    "because", "been",   "before",  "being",   "best",      "better",    "but",    "by",
    "call",    "came",   "can",     "car",     "city",      "come",      "could",  "day",
    "did",     "do",     "does",    "done",    "down",      "each",      "even",   "ever",
    "eye",     "face",   "fact",    "far",     "feel",      "few",       "find",   "first",
    "for",     "friend", "from",    "gave",    "get",       "give",      "go",     "going",
    "good",    "got",    "great",   "had",     "has",       "have",      "he",     "head",
    "hear",    "help",   "her",     "here",    "high",      "him",       "his",    "home",
    "house",   "how",    "i",       "if",      "in",        "into",      "is",     "it",
    "its",     "just",   "keep",    "kind",    "know",      "last",      "late",   "leave",
    "let",     "life",   "like",    "line",    "little",    "long",      "look",   "made",
    "make",    "man",    "many",    "may",     "me",        "mean",      "men",    "might",
    "money",   "more",   "most",    "mother",  "much",      "must",      "my",     "name",
    "need",    "never",  "new",     "next",    "night",     "no",        "not",    "nothing",
    "now",     "number", "of",      "off",     "often",     "oh",        "old",    "on",
    "once",    "only",   "or",      "other",   "our",       "out",       "over",   "own",
    "people",  "phone",  "place",   "point",   "problem",   "read",      "really", "room",
    "said",    "same",   "saw",     "say",     "school",    "see",       "seem",   "she",
    "should",  "show",   "so",      "some",    "something", "soon",      "still",  "such",
    "sure",    "take",   "talk",    "tell",    "than",      "thank",     "that",   "the",
    "their",   "them",   "then",    "there",   "these",     "they",      "thing",  "think",
    "this",    "those",  "thought", "through", "time",      "to",        "today",  "told",
    "too",     "train",  "try",     "turn",    "under",     "until",     "up",     "us",
    "use",     "very",   "walk",    "want",    "was",       "water",     "way",    "we",
    "week",    "well",   "went",    "were",    "what",      "when",      "where",  "which",
    "while",   "who",    "why",     "will",    "with",      "woman",     "word",   "work",
    "world",   "would",  "write",   "year",    "yes",       "yesterday", "yet",    "you",
    "young",   "your"};

// The words of a JSGF grammar: lower-case tokens of its rule bodies, without
// rule names, weights, tags and comments.
std::set<std::string> grammar_words(const std::string& jsgf) {
  std::set<std::string> words;
  std::istringstream lines(jsgf);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string body = line.substr(eq + 1), word;
    bool skip = false;  // inside <rule>, /weight/ or {tag}
    for (char c : body + " ") {
      if (c == '<' || c == '{' || (c == '/' && !skip)) {
        skip = true;
      } else if (c == '>' || c == '}' || c == '/') {
        skip = false;
      } else if (!skip && (std::isalpha(static_cast<unsigned char>(c)) || c == '\'')) {
        word.push_back(char(std::tolower(static_cast<unsigned char>(c))));
        continue;
      }
      if (!word.empty()) words.insert(std::exchange(word, std::string()));
    }
  }
  return words;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

Result<std::vector<Pronunciation>> read_dictionary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return make_error(file.string() + ": error: cannot open the pronunciation dictionary");
  std::vector<Pronunciation> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    Pronunciation p;
    if (!(words >> p.word)) continue;  // blank or comment
    std::string phone;
    while (words >> phone) {
      for (char c : phone)
        if (!std::isupper(static_cast<unsigned char>(c)))
          return make_error(Diagnostic{file.string(), n, int(line.find(phone)) + 1,
                                       "phone '" + phone + "' of '" + p.word +
                                           "' is not an upper-case phone name (e.g. K AE R)"}
                                .format());
      p.phones += (p.phones.empty() ? "" : " ") + phone;
    }
    if (p.phones.empty())
      return make_error(Diagnostic{file.string(), n, 1, "'" + p.word + "' has no phones"}.format());
    out.push_back(std::move(p));
  }
  return out;
}

Result<std::vector<std::string>> split_decoder_args(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string token; in >> token;) out.push_back(token);
  if (out.size() % 2 != 0)
    return make_error("decoder arguments '" + text + "': expected name/value pairs");
  for (std::size_t i = 0; i < out.size(); i += 2)
    if (out[i].size() < 2 || out[i][0] != '-')
      return make_error("decoder arguments '" + text + "': '" + out[i] +
                        "' is not an argument name (e.g. -wip)");
  return out;
}

Result<std::unique_ptr<Decoder>> Decoder::create(const DecoderOptions& o) {
  for (const auto& [what, path] :
       {std::pair{"acoustic model", o.model_dir}, std::pair{"dictionary", o.dictionary}})
    if (!std::filesystem::exists(path))
      return make_error(std::string(what) + " not found: " + path.string() +
                        " (Debian package pocketsphinx-en-us)");
  std::vector<Pronunciation> extra;
  if (!o.extra_dictionary.empty()) {
    auto read = read_dictionary(o.extra_dictionary);
    if (!read) return read.error();
    extra = std::move(*read);
  }

  std::unique_ptr<Decoder> d(new Decoder());
  d->options_ = o;
  const std::string hmm = o.model_dir.string(), dict = o.dictionary.string();
  const std::string beam = number(o.beam), wbeam = number(o.word_beam),
                    lw = number(o.language_weight);
  // Our own VAD cuts utterances: the decoder must see every frame it is given.
  // argv[0] is a program name to the parser; the rest are name/value pairs,
  // the project's extra arguments last so that they win.
  std::vector<std::string> args = {"sortcell",
                                   "-hmm",
                                   hmm,
                                   "-dict",
                                   dict,
                                   "-beam",
                                   beam,
                                   "-wbeam",
                                   wbeam,
                                   "-lw",
                                   lw,
                                   "-remove_silence",
                                   "no",
                                   "-remove_noise",
                                   o.remove_noise ? "yes" : "no",
                                   "-bestpath",
                                   "yes",
                                   "-logfn",
                                   "/dev/null"};
  for (std::size_t i = 0; i + 1 < o.extra_args.size(); i += 2) {
    auto same = std::find(args.begin() + 1, args.end(), o.extra_args[i]);
    if (same != args.end() && (same - args.begin()) % 2 == 1) {
      *(same + 1) = o.extra_args[i + 1];  // a repeated name: the later value
    } else {
      args.push_back(o.extra_args[i]);
      args.push_back(o.extra_args[i + 1]);
    }
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  d->config_ = cmd_ln_parse_r(nullptr, ps_args(), std::int32_t(argv.size()), argv.data(), TRUE);
  if (!d->config_)
    return make_error(
        "PocketSphinx refused its configuration (an unknown decoder argument or a bad value)");
  d->ps_ = ps_init(d->config_);
  if (!d->ps_) return make_error("PocketSphinx could not load the model in " + hmm);
  for (std::size_t i = 0; i < extra.size(); ++i) {
    const bool last = i + 1 == extra.size();
    if (ps_add_word(d->ps_, extra[i].word.c_str(), extra[i].phones.c_str(), last) < 0)
      return make_error(o.extra_dictionary.string() + ": error: PocketSphinx refused '" +
                        extra[i].word + "' (" + extra[i].phones +
                        "): unknown phone for this acoustic model?");
  }
  return d;
}

Decoder::~Decoder() {
  if (ps_) ps_free(ps_);
  if (config_) cmd_ln_free_r(config_);
}

bool Decoder::knows(const std::string& word) const {
  char* phones = ps_lookup_word(ps_, word.c_str());
  const bool known = phones != nullptr;
  ckd_free(phones);
  return known;
}

Status Decoder::set_grammar(const std::string& jsgf) {
  has_grammar_ = false;
  if (ps_set_jsgf_string(ps_, kGrammarSearch, jsgf.c_str()) < 0)
    return make_error(
        "PocketSphinx refused the grammar (a word without pronunciation, or a "
        "JSGF syntax error)");
  // The reference: any sequence of the grammar's words and frequent English words.
  std::set<std::string> words = grammar_words(jsgf);
  words.insert(std::begin(kFillerWords), std::end(kFillerWords));
  std::string loop = "#JSGF V1.0;\ngrammar loop;\npublic <loop> = <word>+;\n<word> = ";
  bool first = true;
  for (const auto& w : words) {
    if (!knows(w)) continue;
    loop += (first ? "" : " | ") + w;
    first = false;
  }
  loop += ";\n";
  if (ps_set_jsgf_string(ps_, kLoopSearch, loop.c_str()) < 0)
    return make_error("PocketSphinx refused the word loop of the grammar's words");
  has_grammar_ = true;
  return {};
}

Result<double> Decoder::run(ps_decoder_s* ps, const std::vector<std::int16_t>& samples,
                            Hypothesis* words,
                            const std::function<bool(const std::string&)>& accept) {
  if (ps_start_utt(ps) < 0) return make_error("PocketSphinx could not start an utterance");
  ps_process_raw(ps, samples.data(), samples.size(), FALSE, TRUE);
  ps_end_utt(ps);
  std::int32_t score = 0;
  const char* hyp = ps_get_hyp(ps, &score);
  const int frames = ps_get_n_frames(ps);
  if (frames <= 0) return 0.0;
  // Segment scores are log-probabilities in logmath units, shifted right by
  // SENSCR_SHIFT (10 bits) for senone scores: undo both to get natural logs.
  logmath_t* lmath = ps_get_logmath(ps);
  const double nats = logmath_log_to_ln(lmath, 1 << 10);
  double ascr = 0.0;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    std::int32_t a = 0, l = 0, b = 0;
    ps_seg_prob(seg, &a, &l, &b);
    ascr += a * nats;
  }
  if (words) {
    words->frames = frames;
    words->text = hyp ? hyp : "";
    words->accepted.clear();
    if (!words->text.empty() && accept(words->text)) {
      words->accepted = words->text;
    } else if (!words->text.empty()) {
      ps_nbest_t* nb = ps_nbest(ps);
      for (int n = 0; nb && n < options_.nbest; ++n) {
        std::int32_t s = 0;
        const char* alt = ps_nbest_hyp(nb, &s);
        if (alt && *alt && words->text != alt && accept(alt)) {
          words->accepted = alt;
          break;
        }
        nb = ps_nbest_next(nb);  // frees the iterator at the end
      }
      if (nb) ps_nbest_free(nb);
    }
  }
  return hyp && *hyp ? ascr / frames : -1e9;
}

Result<Hypothesis> Decoder::decode(const std::vector<std::int16_t>& samples,
                                   const std::function<bool(const std::string&)>& accept) {
  if (!has_grammar_) return make_error("no grammar set");
  Hypothesis h;
  if (ps_set_search(ps_, kGrammarSearch) < 0) return make_error("grammar search lost");
  auto g = run(ps_, samples, &h, accept);
  if (!g) return g.error();
  h.grammar_ascr = *g;
  if (h.text.empty()) return h;
  if (ps_set_search(ps_, kLoopSearch) < 0) return make_error("word loop search lost");
  auto loop = run(ps_, samples, nullptr, accept);
  if (!loop) return loop.error();
  h.loop_ascr = *loop;
  return h;
}

}  // namespace sortcell::speech
