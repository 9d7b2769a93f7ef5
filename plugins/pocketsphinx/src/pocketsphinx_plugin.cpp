// SpeechIO `pocketsphinx`: commands recognised by PocketSphinx with a grammar
// generated from the lexicon and the scene; speech out with espeak-ng.
#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>

#include "audio.hpp"
#include "capture.hpp"
#include "decoder.hpp"
#include "grammar.hpp"
#include "sortcell/speech_io.hpp"
#include "sortcell/understanding/understanding.hpp"
#include "voice.hpp"

namespace sortcell {
namespace {

using speech::Audio;

constexpr const char* kModel = "/usr/share/pocketsphinx/model/en-us";

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

class PocketSphinxSpeech final : public SpeechIO {
 public:
  static ParamSpecs parameters() {
    return {
        param_string("input", "device",
                     "where speech comes from: device (the default capture device), - (raw "
                     "16 kHz 16-bit mono on stdin) or a WAV/.raw file"),
        param_path("script", std::string(),
                   "user turns, one a line: 'wav: PATH' decodes that file, other lines are "
                   "typed text; a line starting 'while moving:' is said while the arm "
                   "moves; overrides input"),
        param_path("model", std::string(kModel) + "/en-us", "PocketSphinx acoustic model folder"),
        param_path("dictionary", std::string(kModel) + "/cmudict-en-us.dict",
                   "pronunciation dictionary"),
        param_path("extra_dictionary", std::string("speech/extra.dic"),
                   "project pronunciations of words the dictionary lacks (carambola ...)"),
        param_path("lexicon", std::string(),
                   "folder of the understanding's lexicons (default: the project's)"),
        param_double("scene_weight", 3.0, 1.0, 100.0,
                     "grammar weight of the scene's own words against other words"),
        param_double("reject_gap", 0.2, -5.0, 20.0,
                     "reject when the grammar path is this much worse per frame than a free "
                     "loop of words (natural log)"),
        param_double("gap_scale", 0.1, 0.01, 10.0, "softness of the confidence around reject_gap"),
        param_double("beam", 1e-48, 1e-100, 1e-10, "decoder beam"),
        param_double("word_beam", 7e-29, 1e-100, 1e-10, "decoder word beam"),
        param_double("language_weight", 6.5, 0.5, 30.0, "weight of grammar probabilities"),
        param_bool("remove_noise", false,
                   "PocketSphinx's own noise removal; its noise estimate carries over from "
                   "one utterance to the next (and from the grammar pass to the word loop)"),
        param_string("decoder_args", std::string(),
                     "more PocketSphinx arguments, name/value pairs (e.g. '-wip 0.1 -silprob "
                     "0.1'); they win over the settings above"),
        param_string("vtln", "0.9 1 1.1 1.2",
                     "vocal tract length normalisation: frequency warp factors tried on each "
                     "utterance; the grammar and the word loop each score at their best one; 1 "
                     "for none (five times faster)"),
        param_bool("british", true,
                   "also hear British pronunciations of the grammar's words (no R after a "
                   "vowel, the vowels of box and basket), derived from the dictionary's"),
        param_int("nbest", 10, 1, 100, "hypotheses checked against the parser"),
        param_double("timeout", 8.0, 0.5, 3600.0,
                     "seconds of audio without speech before listen() reports silence"),
        param_double("vad_threshold_db", 10.0, 2.0, 40.0, "speech: dB above the noise floor"),
        param_double("vad_min_level_db", -55.0, -90.0, 0.0, "speech: at least this loud (dBFS)"),
        param_string("denoise", "mmse",
                     "noise reduction before recognition: none, or mmse (MMSE log-spectral "
                     "amplitude estimator with a noise estimate from the quiet frames)",
                     {"none", "mmse"}),
        param_double("denoise_floor_db", -30.0, -60.0, 0.0,
                     "mmse: the lowest gain (dB); what is left of the noise"),
        param_double("end_silence", 0.6, 0.1, 5.0, "seconds of quiet that end an utterance"),
        param_string("speak_to", "device", "where say() goes: device or wav", {"device", "wav"}),
        param_path("wav_out", std::string(),
                   "speak_to wav: a .wav file (rewritten by each say) or a folder of "
                   "numbered say_NNNN.wav"),
        param_string("voice_en", "en-us", "espeak-ng voice for English"),
        param_string("voice_zh", "cmn", "espeak-ng voice for Chinese"),
        param_int("rate", 160, 80, 450, "speaking rate, words per minute"),
        param_int("pitch", 50, 0, 100, "voice pitch"),
    };
  }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    speech::DecoderOptions d;
    d.model_dir = p.get_path("model");
    d.dictionary = p.get_path("dictionary");
    d.extra_dictionary = p.get_path("extra_dictionary");
    d.beam = p.get_double("beam");
    d.word_beam = p.get_double("word_beam");
    d.language_weight = p.get_double("language_weight");
    d.nbest = int(p.get_int("nbest"));
    d.remove_noise = p.get_bool("remove_noise");
    auto extra = speech::split_decoder_args(p.get_string("decoder_args"));
    if (!extra) return extra.error();
    d.extra_args = std::move(*extra);
    auto warps = speech::parse_warps(p.get_string("vtln"));
    if (!warps) return warps.error();
    d.warps = std::move(*warps);
    d.british = p.get_bool("british");
    if (!std::filesystem::exists(d.extra_dictionary)) {
      log().warn("no extra dictionary at {}; words missing from the dictionary stay unheard",
                 d.extra_dictionary.string());
      d.extra_dictionary.clear();
    }
    auto decoder = speech::Decoder::create(d);
    if (!decoder) return decoder.error();
    decoder_ = std::move(*decoder);

    const auto lexicon_dir = !p.get_string("lexicon").empty()
                                 ? p.get_path("lexicon")
                                 : understanding::default_lexicon_dir();
    auto understanding = understanding::Understanding::load(lexicon_dir);
    if (!understanding) return understanding.error();
    understanding_ = std::move(*understanding);

    grammar_options_.scene_weight = p.get_double("scene_weight");
    reject_gap_ = p.get_double("reject_gap");
    gap_scale_ = p.get_double("gap_scale");
    timeout_ = p.get_double("timeout");
    vad_.threshold_db = p.get_double("vad_threshold_db");
    vad_.min_level_db = p.get_double("vad_min_level_db");
    vad_.end_silence = p.get_double("end_silence");
    denoise_ = p.get_string("denoise") == "mmse";
    denoise_options_.floor_db = p.get_double("denoise_floor_db");
    speak_to_ = p.get_string("speak_to");
    if (!p.get_string("wav_out").empty()) wav_out_ = p.get_path("wav_out");
    if (speak_to_ == "wav" && wav_out_.empty())
      return make_error("speak_to: wav needs wav_out (a .wav file or a folder)");
    voice_en_ = {p.get_string("voice_en"), int(p.get_int("rate")), int(p.get_int("pitch"))};
    voice_zh_ = {p.get_string("voice_zh"), int(p.get_int("rate")), int(p.get_int("pitch"))};

    if (!p.get_string("script").empty()) {
      script_path_ = p.get_path("script");
      script_.open(script_path_);
      if (!script_) return make_error(script_path_.string() + ": error: cannot open the script");
    } else {
      input_ = p.get_string("input");
      if (input_ != "device" && input_ != "-") {
        std::filesystem::path file = input_;
        if (file.is_relative()) file = p.base_dir() / file;
        auto audio = speech::read_audio(file);
        if (!audio) return audio.error();
        file_audio_ = speech::resample(*audio, speech::kDecoderRate);
      }
    }
    return rebuild_grammar();
  }

  void on_shutdown() noexcept override {
    capture_.reset();  // joins the capture thread before the microphone goes
    decoder_.reset();
    microphone_.reset();
  }

  Status do_set_vocabulary(const Vocabulary& vocabulary) override {
    const bool same = vocabulary.scene_objects == vocabulary_.scene_objects &&
                      vocabulary.scene_colours == vocabulary_.scene_colours &&
                      vocabulary.destinations == vocabulary_.destinations &&
                      vocabulary.locations == vocabulary_.locations;
    vocabulary_ = vocabulary;
    return same ? Status{} : rebuild_grammar();
  }

  Result<Utterance> do_listen() override {
    if (script_path_.empty()) return live() ? listen_live() : listen_stream();
    auto line = next_script_line();
    if (!line) {
      Utterance closed;
      closed.status = Utterance::Status::Closed;
      return closed;
    }
    if (line->text.rfind(kWhileMoving, 0) == 0)
      line->text = trim(line->text.substr(kWhileMoving.size()));
    return script_turn(*line);
  }

  // What was said while the arm moves: a script's next line when it is marked
  // "while moving:"; from a live source, an utterance the capture thread has
  // finished. A file input has no time of its own: nothing is said meanwhile.
  Result<Utterance> do_poll() override {
    if (!script_path_.empty()) {
      if (!lookahead_) lookahead_ = next_script_line();
      if (!lookahead_ || lookahead_->text.rfind(kWhileMoving, 0) != 0) return Utterance{};
      return do_listen();
    }
    if (!live()) return Utterance{};
    if (auto st = start_capture(); !st) return st.error();
    auto captured = capture_->take();
    if (!captured) return captured.error();
    if (captured->kind != speech::Captured::Kind::Utterance) return Utterance{};
    return recognise(captured->samples);
  }

  Status do_say(const std::string& text, const std::string& language) override {
    const bool zh = language == "zh" || language == "cmn";
    auto audio = speech::synthesise(text, zh ? voice_zh_ : voice_en_);
    if (!audio) return audio.error();
    log().info("say [{}]: {}", language, text);
    if (speak_to_ == "device") return speech::play(*audio);
    std::filesystem::path file = wav_out_;
    if (file.extension() != ".wav") {
      char name[32];
      std::snprintf(name, sizeof name, "say_%04d.wav", ++said_);
      file /= name;
    }
    return speech::write_wav(file, *audio);
  }

 private:
  Status rebuild_grammar() {
    const auto grammar = speech::build_grammar(
        understanding_.lexicon("en"), vocabulary_,
        [&](const std::string& w) { return decoder_->knows(w); }, grammar_options_);
    for (const auto& phrase : grammar.skipped)
      log().debug("grammar: '{}' left out (no pronunciation)", phrase);
    if (!grammar.skipped.empty())
      log().info(
          "grammar: {} lexicon phrases have no pronunciation (add them to the extra "
          "dictionary)",
          grammar.skipped.size());
    return decoder_->set_grammar(grammar.jsgf);
  }

  struct ScriptLine {
    std::string text;
    int number = 0;
  };
  // The next turn of the script: a non-empty line that is not a # comment.
  std::optional<ScriptLine> next_script_line() {
    if (lookahead_) return std::exchange(lookahead_, std::nullopt);
    std::string line;
    for (int n = script_line_ + 1; std::getline(script_, line); ++n) {
      script_line_ = n;
      line = trim(line);
      if (!line.empty() && line[0] != '#') return ScriptLine{line, n};
    }
    return std::nullopt;
  }

  // `wav: PATH` is decoded from that file; any other line is a typed turn.
  Result<Utterance> script_turn(const ScriptLine& line) {
    if (line.text.rfind("wav:", 0) != 0) {
      Utterance typed;
      typed.status = Utterance::Status::Heard;
      typed.text = line.text;
      typed.confidence = 1.0;
      typed.language = understanding_.understand(line.text).language;
      return typed;
    }
    std::filesystem::path file = trim(line.text.substr(4));
    if (file.is_relative()) file = script_path_.parent_path() / file;
    auto audio = speech::read_audio(file);
    if (!audio)
      return make_error(
          Diagnostic{script_path_.string(), line.number, 1, audio.message()}.format());
    Audio clip = speech::resample(*audio, speech::kDecoderRate);
    // A whole turn: the noise estimate sees all of it, and the VAD the cleaned audio.
    if (denoise_)
      clip.samples = speech::denoise_mmse(clip.samples, clip.sample_rate, denoise_options_);
    return recognise(speech::speech_span(clip, vad_), true);
  }

  // The capture device and stdin are live: they go on while the arm moves.
  bool live() const { return input_ == "device" || input_ == "-"; }

  Status start_capture() {
    if (capture_) return {};
    if (input_ == "device" && !microphone_) {
      auto mic = speech::Microphone::open();
      if (!mic) return mic.error();
      microphone_ = std::move(*mic);
    }
    speech::Source source;
    if (input_ == "device") {
      source = [mic = microphone_.get()](std::int16_t* out,
                                         std::size_t count) -> Result<speech::Chunk> {
        if (auto st = mic->read(out, count); !st) return st.error();
        return speech::Chunk{count, false};
      };
    } else {
      source = read_stdin;
    }
    capture_ = std::make_unique<speech::Capture>(std::move(source), vad_);
    return {};
  }

  // Raw 16-bit samples from stdin, waiting at most 100 ms so that a stop is noticed.
  static Result<speech::Chunk> read_stdin(std::int16_t* out, std::size_t count) {
    pollfd in{STDIN_FILENO, POLLIN, 0};
    if (::poll(&in, 1, 100) <= 0) return speech::Chunk{};
    const ssize_t n = ::read(STDIN_FILENO, out, count * 2);
    if (n <= 0) return speech::Chunk{0, true};
    // An odd byte count leaves half a sample: read its other half now.
    if (n % 2 && ::read(STDIN_FILENO, reinterpret_cast<char*>(out) + n, 1) != 1)
      return speech::Chunk{std::size_t(n / 2), true};
    return speech::Chunk{std::size_t((n + 1) / 2), false};
  }

  Result<Utterance> listen_live() {
    Utterance quiet;
    if (auto st = start_capture(); !st) return st.error();
    auto captured = capture_->wait(timeout_, [&] { return context().stopping(); });
    if (!captured) return captured.error();
    switch (captured->kind) {
      case speech::Captured::Kind::Utterance:
        returned_any_ = true;
        return recognise(captured->samples);
      case speech::Captured::Kind::Ended:
        if (!returned_any_) {  // a stream without speech: say so once
          returned_any_ = true;
          return quiet;
        }
        quiet.status = Utterance::Status::Closed;
        return quiet;
      case speech::Captured::Kind::Nothing:
        break;
    }
    return quiet;  // silence until the timeout (or a stop)
  }

  // Reads up to `count` samples from the input file; 0 at its end.
  std::size_t read_file_chunk(std::int16_t* out, std::size_t count) {
    const std::size_t n = std::min(count, file_audio_.samples.size() - file_pos_);
    std::copy_n(file_audio_.samples.begin() + std::ptrdiff_t(file_pos_), n, out);
    file_pos_ += n;
    return n;
  }

  Result<Utterance> listen_stream() {
    Utterance quiet;
    if (stream_ended_) {
      quiet.status = Utterance::Status::Closed;
      return quiet;
    }
    speech::Vad vad(vad_);
    std::vector<std::int16_t> chunk(speech::kDecoderRate / 10);  // 100 ms
    double heard_for = 0.0;
    while (!context().stopping()) {
      const std::size_t n = read_file_chunk(chunk.data(), chunk.size());
      if (n == 0) {
        stream_ended_ = true;
        if (vad.flush()) return recognise(vad.take());
        if (!returned_any_) {  // a recording without speech: say so once
          returned_any_ = true;
          return quiet;
        }
        quiet.status = Utterance::Status::Closed;
        return quiet;
      }
      if (vad.feed(chunk.data(), n)) {
        returned_any_ = true;
        return recognise(vad.take());
      }
      heard_for += double(n) / speech::kDecoderRate;
      if (!vad.in_speech() && heard_for >= timeout_) break;
    }
    return quiet;  // silence until the timeout (or a stop)
  }

  // `denoised`: the samples went through the noise reduction already.
  Result<Utterance> recognise(std::vector<std::int16_t> samples, bool denoised = false) {
    Utterance u;
    u.language = "en";
    if (samples.empty()) return u;  // Silence
    if (denoise_ && !denoised)
      samples = speech::denoise_mmse(samples, speech::kDecoderRate, denoise_options_);
    // The first hypothesis the parser makes sense of (the grammar allows fragments).
    auto h = decoder_->decode(samples, [&](const std::string& text) {
      return understanding_.understand(text, "en").intent != Intent::Unknown;
    });
    if (!h) return h.error();
    u.status = Utterance::Status::Rejected;
    if (h->text.empty()) {
      log().debug("no grammar path through {:.2f} s of speech", samples.size() / 16000.0);
      return u;
    }
    // Confidence from how much worse the grammar fits the sound than free words.
    const double gap = h->gap();
    u.confidence = 1.0 / (1.0 + std::exp((gap - reject_gap_) / gap_scale_));
    std::optional<std::string> best;
    if (!h->accepted.empty()) best = h->accepted;
    log().debug("heard '{}' (best path '{}'), gap {:.3f}/frame, confidence {:.2f}",
                best.value_or("?"), h->text, gap, u.confidence);
    if (gap > reject_gap_ || !best) return u;
    u.status = Utterance::Status::Heard;
    u.text = *best;
    return u;
  }

  std::unique_ptr<speech::Decoder> decoder_;
  understanding::Understanding understanding_;
  speech::GrammarOptions grammar_options_;
  speech::VadOptions vad_;
  bool denoise_ = false;
  speech::DenoiseOptions denoise_options_;
  Vocabulary vocabulary_;
  double reject_gap_ = 0.2, gap_scale_ = 0.1, timeout_ = 8.0;
  std::string speak_to_ = "device";
  std::filesystem::path wav_out_;
  speech::VoiceSettings voice_en_, voice_zh_;
  int said_ = 0;

  static constexpr std::string_view kWhileMoving = "while moving:";
  std::filesystem::path script_path_;
  std::ifstream script_;
  int script_line_ = 0;
  std::optional<ScriptLine> lookahead_;
  std::string input_ = "device";
  Audio file_audio_;
  std::size_t file_pos_ = 0;
  bool stream_ended_ = false, returned_any_ = false;
  std::unique_ptr<speech::Microphone> microphone_;
  std::unique_ptr<speech::Capture>
      capture_;  // the live source's thread, from the first listen/poll
};

}  // namespace
}  // namespace sortcell

SORTCELL_PLUGIN(sortcell::PocketSphinxSpeech, sortcell::SpeechIO, "pocketsphinx", "1.0.0",
                "PocketSphinx commands with a grammar from the lexicon and scene; espeak-ng voice");
