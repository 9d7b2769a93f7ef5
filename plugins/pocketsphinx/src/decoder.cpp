#include "decoder.hpp"

#include <pocketsphinx.h>
#include <sphinxbase/fe.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "accent.hpp"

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

Result<std::vector<double>> parse_warps(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  for (std::string token; in >> token;) {
    std::size_t used = 0;
    double w = 0.0;
    try {
      w = std::stod(token, &used);
    } catch (const std::exception&) {
    }
    if (used != token.size() || !(w >= 0.7 && w <= 1.4))
      return make_error("vtln '" + text + "': '" + token +
                        "' is not a warp factor between 0.7 and 1.4");
    out.push_back(w);
  }
  if (out.empty()) return make_error("vtln '" + text + "': expected warp factors (1 for none)");
  return out;
}

namespace {
// The decoder's command line: argv[0] is a program name to the parser; the rest
// are name/value pairs, the project's extra arguments last so that they win.
std::vector<std::string> command_line(const DecoderOptions& o) {
  // Our own VAD cuts utterances: the decoder must see every frame it is given.
  std::vector<std::string> args = {"sortcell",
                                   "-hmm",
                                   o.model_dir.string(),
                                   "-dict",
                                   o.dictionary.string(),
                                   "-beam",
                                   number(o.beam),
                                   "-wbeam",
                                   number(o.word_beam),
                                   "-lw",
                                   number(o.language_weight),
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
  return args;
}

cmd_ln_t* parse(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cmd_ln_parse_r(nullptr, ps_args(), std::int32_t(argv.size()), argv.data(), TRUE);
}
}  // namespace

// A whole utterance's cepstra, as PocketSphinx's own full-utterance path makes
// them. Each search gets a copy: the decoder normalises them in place.
struct Decoder::Cepstra {
  std::vector<mfcc_t> values;  // frame after frame
  std::size_t width = 0;
  Cepstra(fe_t* fe, const std::vector<std::int16_t>& samples)
      : width(std::size_t(fe_get_output_size(fe))) {
    const std::int16_t* data = samples.data();
    std::size_t left = samples.size();
    std::int32_t n = 0;
    fe_process_frames(fe, nullptr, &left, nullptr, &n, nullptr);  // counts only
    values.resize((std::size_t(n) + 1) * width);
    std::vector<mfcc_t*> rows = this->rows();
    fe_start_utt(fe);
    fe_process_frames(fe, &data, &left, rows.data(), &n, nullptr);
    std::int32_t tail = 0;
    fe_end_utt(fe, rows[std::size_t(n)], &tail);
    values.resize(std::size_t(n + tail) * width);
  }
  std::vector<mfcc_t*> rows() {
    std::vector<mfcc_t*> out;
    for (std::size_t i = 0; i < values.size(); i += width) out.push_back(values.data() + i);
    return out;
  }
};

Result<std::unique_ptr<Decoder>> Decoder::create(const DecoderOptions& o) {
  for (const auto& [what, path] :
       {std::pair{"acoustic model", o.model_dir}, std::pair{"dictionary", o.dictionary}})
    if (!std::filesystem::exists(path))
      return make_error(std::string(what) + " not found: " + path.string() +
                        " (Debian package pocketsphinx-en-us)");
  if (o.warps.empty()) return make_error("no VTLN warp factor given (1 for none)");
  std::vector<Pronunciation> extra;
  if (!o.extra_dictionary.empty()) {
    auto read = read_dictionary(o.extra_dictionary);
    if (!read) return read.error();
    extra = std::move(*read);
  }

  std::unique_ptr<Decoder> d(new Decoder());
  d->options_ = o;
  const auto args = command_line(o);
  d->config_ = parse(args);
  if (!d->config_)
    return make_error(
        "PocketSphinx refused its configuration (an unknown decoder argument or a bad value)");
  d->ps_ = ps_init(d->config_);
  if (!d->ps_)
    return make_error("PocketSphinx could not load the model in " + o.model_dir.string());
  for (std::size_t i = 0; i < extra.size(); ++i) {
    const bool last = i + 1 == extra.size();
    if (ps_add_word(d->ps_, extra[i].word.c_str(), extra[i].phones.c_str(), last) < 0)
      return make_error(o.extra_dictionary.string() + ": error: PocketSphinx refused '" +
                        extra[i].word + "' (" + extra[i].phones +
                        "): unknown phone for this acoustic model?");
  }
  // One front end per warp, configured as ps_init configures its own: the
  // command line, then the model's feat.params over it.
  const auto feat_params = o.model_dir / "feat.params";
  for (double w : o.warps) {
    auto warped = args;
    if (w != 1.0)
      warped.insert(warped.end(), {"-warp_type", "inverse_linear", "-warp_params", number(w)});
    FrontEnd f{w, nullptr, parse(warped)};
    if (f.config && std::filesystem::exists(feat_params))
      cmd_ln_parse_file_r(f.config, ps_args(), feat_params.c_str(), FALSE);
    if (f.config) f.fe = fe_init_auto_r(f.config);
    d->front_ends_.push_back(f);
    if (!f.fe) return make_error("PocketSphinx refused the front end of warp " + number(w));
  }
  return d;
}

Decoder::~Decoder() {
  for (auto& f : front_ends_) {
    if (f.fe) fe_free(f.fe);
    if (f.config) cmd_ln_free_r(f.config);
  }
  if (ps_) ps_free(ps_);
  if (config_) cmd_ln_free_r(config_);
}

bool Decoder::knows(const std::string& word) const {
  char* phones = ps_lookup_word(ps_, word.c_str());
  const bool known = phones != nullptr;
  ckd_free(phones);
  return known;
}

// Pronunciations are alternates "word(2)", "word(3)" ... in the dictionary; the
// grammar searches use them all.
void Decoder::add_british_pronunciations(const std::set<std::string>& words) {
  for (const auto& word : words) {
    if (!british_done_.insert(word).second) continue;
    std::vector<std::string> known;
    for (char* p = ps_lookup_word(ps_, word.c_str()); p;) {
      known.emplace_back(p);
      ckd_free(p);
      p = ps_lookup_word(ps_, (word + "(" + std::to_string(known.size() + 1) + ")").c_str());
    }
    for (std::size_t i = 0, n = known.size(); i < n; ++i) {
      std::string british = british_pronunciation(word, known[i]);
      if (std::find(known.begin(), known.end(), british) != known.end()) continue;
      known.push_back(british);
      const std::string name = word + "(" + std::to_string(known.size()) + ")";
      ps_add_word(ps_, name.c_str(), british.c_str(), FALSE);
    }
  }
}

Status Decoder::set_grammar(const std::string& jsgf) {
  has_grammar_ = false;
  // The reference loop: any sequence of the grammar's words and frequent English words.
  std::set<std::string> words = grammar_words(jsgf);
  words.insert(std::begin(kFillerWords), std::end(kFillerWords));
  if (options_.british) add_british_pronunciations(words);
  if (ps_set_jsgf_string(ps_, kGrammarSearch, jsgf.c_str()) < 0)
    return make_error(
        "PocketSphinx refused the grammar (a word without pronunciation, or a "
        "JSGF syntax error)");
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

Result<double> Decoder::run(const char* search, const Cepstra& cepstra, Hypothesis* words,
                            const std::function<bool(const std::string&)>& accept) {
  ps_decoder_t* ps = ps_;
  if (ps_set_search(ps, search) < 0) return make_error(std::string(search) + " search lost");
  if (ps_start_utt(ps) < 0) return make_error("PocketSphinx could not start an utterance");
  Cepstra copy = cepstra;
  auto rows = copy.rows();
  ps_process_cep(ps, rows.data(), int(rows.size()), FALSE, TRUE);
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
  // Each search gets its own best warp: the gap compares the best the grammar can
  // do with the best free words can do. (Taking the word loop's warp for both
  // would favour the loop: its score would be a maximum, the grammar's not.)
  // Scores first, without words; with one warp the grammar goes first, and when
  // it hears nothing the word loop is not needed.
  std::vector<Cepstra> warped;  // one per front end
  for (const auto& f : front_ends_) warped.emplace_back(f.fe, samples);
  std::size_t best = 0;
  std::optional<double> best_loop;
  if (warped.size() > 1) {
    std::optional<double> best_grammar;
    for (std::size_t i = 0; i < warped.size(); ++i) {
      auto loop = run(kLoopSearch, warped[i], nullptr, accept);
      auto grammar = run(kGrammarSearch, warped[i], nullptr, accept);
      if (!loop) return loop.error();
      if (!grammar) return grammar.error();
      if (!best_loop || *loop > *best_loop) best_loop = *loop;
      if (!best_grammar || *grammar > *best_grammar) best_grammar = *grammar, best = i;
    }
  }
  const Cepstra& cepstra = warped[best];
  h.warp = front_ends_[best].warp;
  auto g = run(kGrammarSearch, cepstra, &h, accept);
  if (!g) return g.error();
  h.grammar_ascr = *g;
  if (h.text.empty()) return h;
  if (!best_loop) {
    auto loop = run(kLoopSearch, cepstra, nullptr, accept);
    if (!loop) return loop.error();
    best_loop = *loop;
  }
  h.loop_ascr = *best_loop;
  return h;
}

}  // namespace sortcell::speech
