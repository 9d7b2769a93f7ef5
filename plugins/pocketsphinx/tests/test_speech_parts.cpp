// The parts of the pocketsphinx SpeechIO: audio files, resampling, VAD, the
// grammar generator, the decoder (on PocketSphinx's own test utterance), espeak-ng.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#include "accent.hpp"
#include "audio.hpp"
#include "capture.hpp"
#include "decoder.hpp"
#include "grammar.hpp"
#include "sortcell/understanding/lexicon.hpp"
#include "voice.hpp"

using namespace sortcell;
using namespace sortcell::speech;

namespace {

const std::string kModel = "/usr/share/pocketsphinx/model/en-us";

std::filesystem::path temp_dir(const std::string& name) {
  std::random_device rd;
  auto dir = std::filesystem::temp_directory_path() /
             ("sortcell-speech-" + name + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir;
}

Audio tone(double hz, double seconds, int rate, double amplitude = 8000.0) {
  Audio a;
  a.sample_rate = rate;
  a.samples.resize(std::size_t(seconds * rate));
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    a.samples[i] = std::int16_t(amplitude * std::sin(2 * std::numbers::pi * hz * double(i) / rate));
  return a;
}

// Seconds of faint Gaussian noise at 16 kHz: a quiet room, not digital silence.
Audio hiss(double seconds, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 30.0);
  Audio a;
  a.samples.resize(std::size_t(seconds * 16000));
  for (auto& x : a.samples) x = std::int16_t(noise(rng));
  return a;
}

Audio concat(std::initializer_list<Audio> parts) {
  Audio out;
  out.sample_rate = parts.begin()->sample_rate;
  for (const auto& p : parts)
    out.samples.insert(out.samples.end(), p.samples.begin(), p.samples.end());
  return out;
}

// Zero crossings per second / 2: the frequency of a clean tone.
double frequency(const Audio& a) {
  int crossings = 0;
  for (std::size_t i = 1; i < a.samples.size(); ++i)
    crossings += (a.samples[i - 1] < 0) != (a.samples[i] < 0);
  return crossings / 2.0 / a.seconds();
}

DecoderOptions decoder_options() {
  DecoderOptions o;
  o.model_dir = kModel + "/en-us";
  o.dictionary = kModel + "/cmudict-en-us.dict";
  return o;
}

}  // namespace

TEST_CASE("WAV files round-trip; bad files are refused with the file named; writes are atomic") {
  const auto dir = temp_dir("wav");
  Audio a = tone(440.0, 0.5, 22050);
  REQUIRE(write_wav(dir / "a.wav", a).ok());
  auto back = read_wav(dir / "a.wav");
  REQUIRE(back.ok());
  CHECK(back->sample_rate == 22050);
  CHECK(back->samples == a.samples);
  CHECK_FALSE(std::filesystem::exists(dir / "a.wav.tmp"));

  std::ofstream(dir / "junk.wav") << "this is not audio";
  auto junk = read_wav(dir / "junk.wav");
  REQUIRE_FALSE(junk.ok());
  CHECK(junk.message().find("junk.wav") != std::string::npos);
  CHECK(junk.message().find("RIFF") != std::string::npos);
  CHECK_FALSE(read_wav(dir / "missing.wav").ok());
  // A failed write leaves the good file alone.
  CHECK_FALSE(write_wav(dir / "a.wav" / "inside.wav", a).ok());
  CHECK(read_wav(dir / "a.wav").ok());
  std::filesystem::remove_all(dir);
}

TEST_CASE("resampling keeps a tone's frequency and removes what the new rate cannot carry") {
  const Audio a = tone(1000.0, 1.0, 22050);
  const Audio b = resample(a, 16000);
  CHECK(b.sample_rate == 16000);
  CHECK(b.samples.size() == 16000);
  CHECK(frequency(b) == doctest::Approx(1000.0).epsilon(0.01));
  // 10 kHz is above the 8 kHz Nyquist of 16 kHz audio: it must (nearly) vanish.
  const Audio high = resample(tone(10000.0, 0.5, 44100), 16000);
  CHECK(energy_db(high.samples.data(), high.samples.size()) < -50.0);
}

TEST_CASE("the VAD finds speech-like sound between silences, and nothing in noise alone") {
  std::mt19937 rng(7);
  auto quiet = [&](double seconds) { return hiss(seconds, rng); };
  const Audio clip = concat({quiet(1.0), tone(300.0, 0.8, 16000), quiet(1.0)});
  const auto span = speech_span(clip, VadOptions{});
  // 0.8 s of tone plus about 0.25 s padding each side.
  CHECK(double(span.size()) / 16000 == doctest::Approx(1.3).epsilon(0.1));
  CHECK(speech_span(quiet(2.0), VadOptions{}).empty());

  // Streaming: two utterances, cut at the silence between them.
  Vad vad;
  const Audio two = concat(
      {quiet(0.5), tone(300.0, 0.5, 16000), quiet(1.0), tone(500.0, 0.5, 16000), quiet(1.0)});
  int utterances = 0;
  for (std::size_t i = 0; i < two.samples.size(); i += 1600) {
    if (vad.feed(&two.samples[i], std::min<std::size_t>(1600, two.samples.size() - i))) {
      ++utterances;
      CHECK(vad.take().size() > 8000);
    }
  }
  CHECK(utterances == 2);
}

TEST_CASE("the MMSE denoiser removes white noise around and under a tone and keeps the tone") {
  std::mt19937 rng(11);
  std::normal_distribution<double> white(0.0, 800.0);  // about 0 dB SNR under the tone
  const Audio clean =
      concat({Audio{16000, std::vector<std::int16_t>(16000)}, tone(700.0, 1.0, 16000, 1600.0),
              Audio{16000, std::vector<std::int16_t>(16000)}});
  Audio noisy = clean;
  for (auto& x : noisy.samples) x = std::int16_t(std::lround(x + white(rng)));
  const auto cleaned = denoise_mmse(noisy.samples);
  REQUIRE(cleaned.size() == noisy.samples.size());
  // The quiet second before the tone: the noise falls by well over 10 dB.
  CHECK(energy_db(cleaned.data() + 2000, 12000) <
        energy_db(noisy.samples.data() + 2000, 12000) - 12.0);
  // Under the tone what is left is close to the tone itself (error well below the noise).
  double err = 0.0, noise = 0.0;
  for (std::size_t i = 18000; i < 30000; ++i) {
    err += std::pow(double(cleaned[i]) - clean.samples[i], 2);
    noise += std::pow(double(noisy.samples[i]) - clean.samples[i], 2);
  }
  CHECK(10.0 * std::log10(err / noise) < -6.0);
  CHECK(frequency(Audio{16000, {cleaned.begin() + 18000, cleaned.begin() + 30000}}) ==
        doctest::Approx(700.0).epsilon(0.02));
  // Clean audio (silence around the tone) passes almost unchanged.
  const auto same = denoise_mmse(clean.samples);
  double diff = 0.0, power = 0.0;
  for (std::size_t i = 0; i < same.size(); ++i) {
    diff += std::pow(double(same[i]) - clean.samples[i], 2);
    power += std::pow(double(clean.samples[i]), 2);
  }
  CHECK(10.0 * std::log10(diff / power) < -30.0);
}

TEST_CASE("the capture thread keeps utterances until asked, and gives up after the timeout") {
  std::mt19937 rng(11);
  auto quiet = [&](double seconds) { return hiss(seconds, rng); };
  const Audio two = concat(
      {quiet(0.5), tone(300.0, 0.5, 16000), quiet(1.0), tone(500.0, 0.5, 16000), quiet(1.0)});
  std::size_t pos = 0;  // read by the capture thread only
  Capture capture(
      [&](std::int16_t* out, std::size_t count) -> Result<Chunk> {
        const std::size_t n = std::min(count, two.samples.size() - pos);
        std::copy_n(two.samples.begin() + std::ptrdiff_t(pos), n, out);
        pos += n;
        return Chunk{n, n == 0};
      },
      VadOptions{});
  auto first = capture.wait(8.0, [] { return false; });
  REQUIRE(first.ok());
  CHECK(first->kind == Captured::Kind::Utterance);
  CHECK(first->samples.size() > 8000);
  // take() never waits: ask until the thread has the second one (or has ended).
  Result<Captured> second = Captured{};
  while (second.ok() && second->kind == Captured::Kind::Nothing) {
    second = capture.take();
    std::this_thread::yield();
  }
  REQUIRE(second.ok());
  CHECK(second->kind == Captured::Kind::Utterance);
  auto end = capture.wait(8.0, [] { return false; });
  REQUIRE(end.ok());
  CHECK(end->kind == Captured::Kind::Ended);

  // An endless quiet source: wait() gives up after 0.5 s of audio; the
  // destructor stops the thread.
  Capture endless(
      [&](std::int16_t* out, std::size_t count) -> Result<Chunk> {
        std::fill_n(out, count, std::int16_t(0));
        return Chunk{count, false};
      },
      VadOptions{});
  auto nothing = endless.wait(0.5, [] { return false; });
  REQUIRE(nothing.ok());
  CHECK(nothing->kind == Captured::Kind::Nothing);
  // A failing source: its error comes out once, then the end.
  Capture failing([](std::int16_t*, std::size_t) -> Result<Chunk> { return make_error("no mic"); },
                  VadOptions{});
  auto failed = failing.wait(8.0, [] { return false; });
  REQUIRE_FALSE(failed.ok());
  CHECK(failed.message() == "no mic");
  CHECK(failing.take()->kind == Captured::Kind::Ended);
}

TEST_CASE(
    "the grammar holds the lexicon's words, weights the scene, and leaves out unpronounceable "
    "words") {
  auto lexicon = understanding::load_lexicon(SORTCELL_LEXICON_DIR "/en.yaml");
  REQUIRE_MESSAGE(lexicon.ok(), (lexicon.ok() ? "" : lexicon.message()));
  Vocabulary scene;
  scene.scene_objects = {"apple"};
  scene.locations = {"left", "right"};
  auto knows = [](const std::string& w) { return w != "carambola" && w != "carambolas"; };
  const Grammar g = build_grammar(*lexicon, scene, knows, GrammarOptions{});
  for (const char* word :
       {" basket", " bananas", " put", " please", " red", " left", " two", " stop"})
    CHECK_MESSAGE(g.jsgf.find(word) != std::string::npos, word);
  CHECK(g.jsgf.find("/3/ apple") != std::string::npos);   // the scene's object
  CHECK(g.jsgf.find("/1/ banana") != std::string::npos);  // still there, lighter
  CHECK(g.jsgf.find("carambola") == std::string::npos);
  CHECK(std::find(g.skipped.begin(), g.skipped.end(), "carambola") != g.skipped.end());
}

TEST_CASE("a pronunciation dictionary with a bad line is refused with file and line") {
  const auto dir = temp_dir("dic");
  std::ofstream(dir / "bad.dic") << "# comment\ncarambola K AE R AH M B OW L AH\nkiwi k iy w iy\n";
  auto bad = read_dictionary(dir / "bad.dic");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find("bad.dic:3:") != std::string::npos);
  std::ofstream(dir / "good.dic") << "carambola K AE R AH M B OW L AH  # star fruit\n";
  auto good = read_dictionary(dir / "good.dic");
  REQUIRE(good.ok());
  REQUIRE(good->size() == 1);
  CHECK((*good)[0].phones == "K AE R AH M B OW L AH");
  std::filesystem::remove_all(dir);
}

TEST_CASE("extra decoder arguments are name/value pairs; other text is refused with a reason") {
  auto ok = split_decoder_args(" -wip 0.2  -silprob 0.1 ");
  REQUIRE(ok.ok());
  CHECK(*ok == std::vector<std::string>{"-wip", "0.2", "-silprob", "0.1"});
  CHECK(split_decoder_args("").ok());
  auto odd = split_decoder_args("-wip");
  REQUIRE_FALSE(odd.ok());
  CHECK(odd.message().find("name/value pairs") != std::string::npos);
  auto name = split_decoder_args("wip 0.2");
  REQUIRE_FALSE(name.ok());
  CHECK(name.message().find("'wip'") != std::string::npos);
  // PocketSphinx itself refuses a name it does not know.
  DecoderOptions o = decoder_options();
  o.extra_args = {"-no_such_argument", "1"};
  if (std::filesystem::exists(o.model_dir)) CHECK_FALSE(Decoder::create(o).ok());
}

TEST_CASE("PocketSphinx's own test utterance decodes as 'go forward ten meters' with its grammar") {
  const std::filesystem::path raw = SPEECH_TEST_DATA "/test/data/goforward.raw";
  const std::filesystem::path gram = SPEECH_TEST_DATA "/test/data/goforward.gram";
  if (!std::filesystem::exists(raw)) {
    MESSAGE("shared speech data missing: skipped");
    return;
  }
  auto decoder = Decoder::create(decoder_options());
  REQUIRE_MESSAGE(decoder.ok(), (decoder.ok() ? "" : decoder.message()));
  std::stringstream jsgf;
  jsgf << std::ifstream(gram).rdbuf();
  REQUIRE((*decoder)->set_grammar(jsgf.str()).ok());
  auto audio = read_audio(raw);
  REQUIRE(audio.ok());
  auto h = (*decoder)->decode(audio->samples, [](const std::string&) { return true; });
  REQUIRE(h.ok());
  CHECK(h->text == "go forward ten meters");
  CHECK(h->accepted == h->text);
  CHECK(h->frames > 200);
  // The words fit the sound about as well as free phones do.
  CHECK(h->gap() < 0.5);
  // When the caller refuses the best path, an n-best alternative is offered.
  auto other = (*decoder)->decode(
      audio->samples, [](const std::string& t) { return t.find("forward") == std::string::npos; });
  REQUIRE(other.ok());
  CHECK(other->text == "go forward ten meters");
  CHECK(other->accepted.find("forward") == std::string::npos);
  // The same audio again gives the same scores: nothing carries over.
  CHECK(other->grammar_ascr == doctest::Approx(h->grammar_ascr).epsilon(1e-9));
  CHECK(other->loop_ascr == doctest::Approx(h->loop_ascr).epsilon(1e-9));

  // Each search gets its own copy of the features (PocketSphinx normalises them
  // in place): a search over reused features would score differently.
  DecoderOptions twice = decoder_options();
  twice.warps = {1.0, 1.0};  // the word loop twice, then the grammar, on fresh features
  auto fresh = Decoder::create(twice);
  REQUIRE(fresh.ok());
  REQUIRE((*fresh)->set_grammar(jsgf.str()).ok());
  auto f = (*fresh)->decode(audio->samples, [](const std::string&) { return true; });
  REQUIRE(f.ok());
  CHECK(f->grammar_ascr == doctest::Approx(h->grammar_ascr).epsilon(1e-9));
  CHECK(f->loop_ascr == doctest::Approx(h->loop_ascr).epsilon(1e-9));

  // With VTLN the words stay; the warp is one of those offered.
  DecoderOptions warped = decoder_options();
  warped.warps = {0.9, 1.0, 1.1};
  auto vtln = Decoder::create(warped);
  REQUIRE(vtln.ok());
  REQUIRE((*vtln)->set_grammar(jsgf.str()).ok());
  auto w = (*vtln)->decode(audio->samples, [](const std::string&) { return true; });
  REQUIRE(w.ok());
  CHECK(w->text == "go forward ten meters");
  CHECK((w->warp == 0.9 || w->warp == 1.0 || w->warp == 1.1));
  CHECK(w->loop_ascr >= h->loop_ascr - 1e-9);  // 1.0 was among them
}

TEST_CASE("VTLN warp factors are numbers between 0.7 and 1.4; other text is refused") {
  auto ok = parse_warps(" 0.9 1  1.1 ");
  REQUIRE(ok.ok());
  CHECK(*ok == std::vector<double>{0.9, 1.0, 1.1});
  for (const char* bad : {"", "1 x", "1.5", "0.5", "1.1a"}) {
    auto refused = parse_warps(bad);
    CHECK_FALSE(refused.ok());
  }
  CHECK(parse_warps("1 2").message().find("'2'") != std::string::npos);
}

TEST_CASE("British pronunciations: no R after a vowel, AO in box, AA in basket") {
  CHECK(british_pronunciation("basket", "B AE S K AH T") == "B AA S K AH T");
  CHECK(british_pronunciation("after", "AE F T ER") == "AA F T AH");
  CHECK(british_pronunciation("box", "B AA K S") == "B AO K S");
  CHECK(british_pronunciation("corner", "K AO R N ER") == "K AO N AH");
  CHECK(british_pronunciation("pear", "P EH R") == "P EH AH");
  // A stressed first ER keeps its vowel; an R before a vowel stays.
  CHECK(british_pronunciation("first", "F ER S T") == "F ER S T");
  CHECK(british_pronunciation("orange", "AO R AH N JH") == "AO R AH N JH");
  CHECK(british_pronunciation("apple", "AE P AH L") == "AE P AH L");
  // The LOT vowel only where the spelling has o and no a.
  CHECK(british_pronunciation("carton", "K AA R T AH N") == "K AA T AH N");
}

TEST_CASE("espeak-ng speaks English and Mandarin without an audio device") {
  auto en = synthesise("Sorting is completed.", VoiceSettings{});
  REQUIRE_MESSAGE(en.ok(), (en.ok() ? "" : en.message()));
  CHECK(en->seconds() > 0.5);
  CHECK(energy_db(en->samples.data(), en->samples.size()) > -40.0);
  auto zh = synthesise("分拣完成了。", VoiceSettings{"cmn", 160, 50});
  REQUIRE(zh.ok());
  CHECK(zh->seconds() > 0.5);
  auto none = synthesise("hello", VoiceSettings{"no-such-voice", 160, 50});
  REQUIRE_FALSE(none.ok());
  CHECK(none.message().find("no-such-voice") != std::string::npos);
}
