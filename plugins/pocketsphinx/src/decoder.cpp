#include "decoder.hpp"

#include <pocketsphinx.h>

#include <fstream>
#include <sstream>

namespace sortcell::speech {
namespace {
constexpr const char* kGrammarSearch = "grammar";
constexpr const char* kPhoneSearch = "phones";
// The CMU phone set of the en-us model: each becomes a one-phone word of the
// free phone loop that rejection compares the grammar path against.
constexpr const char* kPhones[] = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH",
                                   "EH", "ER", "EY", "F",  "G",  "HH", "IH", "IY", "JH", "K",
                                   "L",  "M",  "N",  "NG", "OW", "OY", "P",  "R",  "S",  "SH",
                                   "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH", "SIL"};

std::string phone_word(const char* phone) {
  std::string w = "phn_";
  for (const char* c = phone; *c; ++c) w.push_back(char(std::tolower(static_cast<unsigned char>(*c))));
  return w;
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

Result<std::unique_ptr<Decoder>> Decoder::create(const DecoderOptions& o) {
  for (const auto& [what, path] : {std::pair{"acoustic model", o.model_dir},
                                   std::pair{"dictionary", o.dictionary}})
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
  d->config_ = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(),
                           "-beam", beam.c_str(), "-wbeam", wbeam.c_str(), "-lw", lw.c_str(),
                           "-remove_silence", "no", "-bestpath", "yes", "-logfn", "/dev/null",
                           nullptr);
  if (!d->config_) return make_error("PocketSphinx refused its configuration");
  d->ps_ = ps_init(d->config_);
  if (!d->ps_) return make_error("PocketSphinx could not load the model in " + hmm);
  for (std::size_t i = 0; i < extra.size(); ++i) {
    const bool last = i + 1 == extra.size();
    if (ps_add_word(d->ps_, extra[i].word.c_str(), extra[i].phones.c_str(), last) < 0)
      return make_error(o.extra_dictionary.string() + ": error: PocketSphinx refused '" +
                        extra[i].word + "' (" + extra[i].phones +
                        "): unknown phone for this acoustic model?");
  }
  // The phone loop runs in a decoder of its own with narrow beams: the best
  // free phone sequence is found quickly, and it is only a reference score.
  d->loop_config_ = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict",
                                dict.c_str(), "-beam", "1e-20", "-pbeam", "1e-20", "-wbeam",
                                "1e-10", "-remove_silence", "no", "-logfn", "/dev/null", nullptr);
  d->loop_ = d->loop_config_ ? ps_init(d->loop_config_) : nullptr;
  if (!d->loop_) return make_error("PocketSphinx could not start the phone loop decoder");
  std::string loop = "#JSGF V1.0;\ngrammar phones;\npublic <loop> = <phone>+;\n<phone> = ";
  for (const char* phone : kPhones) {
    const std::string word = phone_word(phone);
    if (ps_add_word(d->loop_, word.c_str(), phone, FALSE) < 0)
      return make_error(std::string("the acoustic model has no phone ") + phone);
    loop += word + (phone == kPhones[std::size(kPhones) - 1] ? ";\n" : " | ");
  }
  if (ps_set_jsgf_string(d->loop_, kPhoneSearch, loop.c_str()) < 0 ||
      ps_set_search(d->loop_, kPhoneSearch) < 0)
    return make_error("PocketSphinx refused the phone loop");
  return d;
}

Decoder::~Decoder() {
  if (ps_) ps_free(ps_);
  if (config_) cmd_ln_free_r(config_);
  if (loop_) ps_free(loop_);
  if (loop_config_) cmd_ln_free_r(loop_config_);
}

bool Decoder::knows(const std::string& word) const {
  char* phones = ps_lookup_word(ps_, word.c_str());
  const bool known = phones != nullptr;
  ckd_free(phones);
  return known;
}

Status Decoder::set_grammar(const std::string& jsgf) {
  if (ps_set_jsgf_string(ps_, kGrammarSearch, jsgf.c_str()) < 0) {
    has_grammar_ = false;
    return make_error("PocketSphinx refused the grammar (a word without pronunciation, or a "
                      "JSGF syntax error)");
  }
  has_grammar_ = ps_set_search(ps_, kGrammarSearch) >= 0;
  return {};
}

Result<double> Decoder::run(ps_decoder_s* ps, const std::vector<std::int16_t>& samples,
                            Hypothesis* words) {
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
    words->nbest.clear();
    if (!words->text.empty()) {
      words->nbest.push_back(words->text);
      ps_nbest_t* nb = ps_nbest(ps);
      for (int n = 0; nb && n < options_.nbest * 4; ++n) {
        std::int32_t s = 0;
        const char* alt = ps_nbest_hyp(nb, &s);
        std::string text = alt ? alt : "";
        bool seen = text.empty();
        for (const auto& t : words->nbest) seen = seen || t == text;
        if (!seen) words->nbest.push_back(std::move(text));
        if (int(words->nbest.size()) >= options_.nbest) break;
        nb = ps_nbest_next(nb);  // frees the iterator at the end
      }
      if (nb) ps_nbest_free(nb);
    }
  }
  return hyp && *hyp ? ascr / frames : -1e9;
}

Result<Hypothesis> Decoder::decode(const std::vector<std::int16_t>& samples) {
  if (!has_grammar_) return make_error("no grammar set");
  Hypothesis h;
  auto g = run(ps_, samples, &h);
  if (!g) return g.error();
  h.grammar_ascr = *g;
  if (h.text.empty()) return h;
  auto p = run(loop_, samples, nullptr);
  if (!p) return p.error();
  h.phone_ascr = *p;
  return h;
}

}  // namespace sortcell::speech
