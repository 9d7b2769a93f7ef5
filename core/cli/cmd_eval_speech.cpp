// sortcell eval-speech: synthesise commands with several synthesisers and
// voices (espeak-ng, flite), add white noise at given SNRs, recognise them with
// the cell's SpeechIO, and report word error rate, rule acquisition (the parse
// of what was heard equals the parse of what was said) and the rejection of
// off-domain sentences. The synthesisers run as programs (Debian's espeak-ng
// and flite), independent of the plugin under test.
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/speech_io.hpp"
#include "sortcell/understanding/understanding.hpp"

extern char** environ;

namespace sortcell::cli {
namespace {

struct Voice {
  std::string name;               // as reported
  std::vector<std::string> argv;  // the program; "{text}" and "{out}" are replaced
};

// Speakers that differ in synthesiser, voice, speed and pitch.
std::vector<Voice> all_voices() {
  return {
      {"espeak-ng en-us s150 p50",
       {"espeak-ng", "-v", "en-us", "-s", "150", "-p", "50", "-w", "{out}", "{text}"}},
      {"espeak-ng en-gb s175 p35",
       {"espeak-ng", "-v", "en-gb", "-s", "175", "-p", "35", "-w", "{out}", "{text}"}},
      {"espeak-ng en-us+f3 s130 p70",
       {"espeak-ng", "-v", "en-us+f3", "-s", "130", "-p", "70", "-w", "{out}", "{text}"}},
      {"flite slt", {"flite", "-voice", "slt", "-t", "{text}", "-o", "{out}"}},
      {"flite rms", {"flite", "-voice", "rms", "-t", "{text}", "-o", "{out}"}},
      {"flite awb", {"flite", "-voice", "awb", "-t", "{text}", "-o", "{out}"}},
      {"flite kal16", {"flite", "-voice", "kal16", "-t", "{text}", "-o", "{out}"}},
  };
}

bool run_program(std::vector<std::string> argv, const std::string& text, const std::string& out) {
  std::vector<char*> args;
  for (auto& a : argv) {
    if (a == "{text}") a = text;
    if (a == "{out}") a = out;
    args.push_back(a.data());
  }
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return false;
  int status = 0;
  return waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// 16-bit mono PCM WAV, as both synthesisers write it.
struct Pcm {
  int rate = 16000;
  std::vector<std::int16_t> samples;
};

bool read_pcm(const std::string& file, Pcm& pcm) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 44 || std::memcmp(b.data(), "RIFF", 4) != 0) return false;
  for (std::size_t pos = 12; pos + 8 <= b.size();) {
    std::uint32_t size = 0;
    std::memcpy(&size, &b[pos + 4], 4);
    if (std::memcmp(&b[pos], "fmt ", 4) == 0) std::memcpy(&pcm.rate, &b[pos + 12], 4);
    if (std::memcmp(&b[pos], "data", 4) == 0) {
      const std::size_t n = std::min<std::size_t>(size, b.size() - pos - 8) / 2;
      pcm.samples.resize(n);
      std::memcpy(pcm.samples.data(), &b[pos + 8], n * 2);
      return true;
    }
    pos += 8 + size + (size & 1u);
  }
  return false;
}

bool write_pcm(const std::string& file, const Pcm& pcm) {
  std::ofstream out(file, std::ios::binary);
  auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](std::uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
  const auto bytes = std::uint32_t(pcm.samples.size() * 2);
  out.write("RIFF", 4);
  u32(36 + bytes);
  out.write("WAVEfmt ", 8);
  u32(16);
  u16(1);
  u16(1);
  u32(std::uint32_t(pcm.rate));
  u32(std::uint32_t(pcm.rate) * 2);
  u16(2);
  u16(16);
  out.write("data", 4);
  u32(bytes);
  out.write(reinterpret_cast<const char*>(pcm.samples.data()), bytes);
  return bool(out);
}

// White noise at `snr_db` below the speech power (10 ms frames louder than -50 dBFS).
Pcm with_noise(const Pcm& clean, double snr_db, std::mt19937& rng) {
  double power = 0.0;
  std::size_t n = 0;
  const std::size_t frame = std::size_t(clean.rate / 100);
  for (std::size_t i = 0; i + frame <= clean.samples.size(); i += frame) {
    double e = 0.0;
    for (std::size_t k = i; k < i + frame; ++k) e += double(clean.samples[k]) * clean.samples[k];
    if (e / frame > std::pow(32768.0 * std::pow(10.0, -50.0 / 20.0), 2)) {
      power += e;
      n += frame;
    }
  }
  const double sigma = n ? std::sqrt(power / double(n) / std::pow(10.0, snr_db / 10.0)) : 0.0;
  std::normal_distribution<double> noise(0.0, sigma);
  Pcm out = clean;
  for (auto& s : out.samples)
    s = std::int16_t(std::clamp(std::lround(s + noise(rng)), -32768L, 32767L));
  return out;
}

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::string w;
  for (char c : text + " ") {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '\'') {
      w.push_back(char(std::tolower(u)));
    } else if (!w.empty()) {
      out.push_back(w);
      w.clear();
    }
  }
  return out;
}

std::size_t edit_distance(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

bool same_rule(const Command& a, const Command& b) {
  return a.intent == b.intent && a.object.name == b.object.name &&
         a.object.colour == b.object.colour && a.object.size == b.object.size &&
         a.object.quantity == b.object.quantity && a.destination.name == b.destination.name &&
         a.destination.location == b.destination.location && a.complete == b.complete;
}

std::vector<std::string> read_lines(const std::string& file) {
  std::vector<std::string> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    out.push_back(line.substr(b, line.find_last_not_of(" \t\r") - b + 1));
  }
  return out;
}

struct EvalOptions {
  std::string config = kernel::default_config_path("fruit_cell_speech.yaml").string();
  std::string commands = kernel::default_config_path("speech/eval_commands.txt").string();
  std::string offdomain = kernel::default_config_path("speech/eval_offdomain.txt").string();
  std::string out = "eval-speech";
  std::vector<double> snrs = {20.0, 10.0};
  std::vector<int> voices;    // indices into all_voices(); empty = all
  std::string synth = "all";  // espeak | flite | all
  std::size_t limit = 0;      // first N commands and off-domain sentences; 0 = all
  std::string cache;          // synthesised WAVs, reused across runs; default OUT/cache
  bool quiet = false;
};

struct Tally {
  std::size_t n = 0, word_errors = 0, ref_words = 0, acquired = 0, rejected = 0;
};

int evaluate(const EvalOptions& o) {
  auto commands = read_lines(o.commands);
  auto offdomain = read_lines(o.offdomain);
  if (o.limit && commands.size() > o.limit) commands.resize(o.limit);
  if (o.limit && offdomain.size() > o.limit) offdomain.resize(o.limit);
  if (commands.empty()) return user_error(o.commands + ": error: no commands to evaluate");
  auto nlu = understanding::Understanding::load(understanding::default_lexicon_dir());
  if (!nlu) return user_error(nlu.error());
  auto config = kernel::load_cell_config(o.config);
  if (!config) return user_error(config.error());
  std::vector<Voice> voices;
  const auto every = all_voices();
  if (o.voices.empty()) voices = every;
  for (int v : o.voices)
    if (v >= 0 && std::size_t(v) < every.size()) voices.push_back(every[std::size_t(v)]);
  std::erase_if(
      voices, [&](const Voice& v) { return o.synth != "all" && v.argv[0].rfind(o.synth, 0) != 0; });
  if (voices.empty()) return user_error("no voice left after --voice and --synth");
  const std::filesystem::path cache =
      o.cache.empty() ? std::filesystem::path(o.out) / "cache" : std::filesystem::path(o.cache);
  std::filesystem::create_directories(o.out);
  std::filesystem::create_directories(cache);

  // Synthesise every sentence by every voice, clean and with noise; one script line each.
  struct Item {
    std::string text, condition, wav;
    bool command = true;
  };
  std::vector<Item> items;
  std::vector<std::string> conditions = {"clean"};
  for (double snr : o.snrs) conditions.push_back(std::to_string(int(snr)) + " dB");
  std::size_t synthesised = 0, reused = 0;
  for (std::size_t v = 0; v < voices.size(); ++v) {
    auto synth = [&](const std::string& text, bool command) {
      // The cache key is the program line and the text: the same speaker saying
      // the same words is synthesised once across runs.
      std::string key = text;
      for (const auto& a : voices[v].argv) key += '\x1f' + a;
      char name[32];
      std::snprintf(name, sizeof name, "%016zx", std::hash<std::string>{}(key));
      const std::string base = (cache / name).string();
      if (std::filesystem::exists(base + ".wav")) {
        ++reused;
      } else {
        const std::string partial = base + ".part.wav";
        if (!run_program(voices[v].argv, text, partial))
          return user_error("could not run " + voices[v].argv[0] +
                            " (apt-get install espeak-ng flite)");
        std::filesystem::rename(partial, base + ".wav");
        ++synthesised;
      }
      Pcm clean;
      if (!read_pcm(base + ".wav", clean)) return user_error(base + ".wav: error: unreadable WAV");
      items.push_back({text, voices[v].name + " | clean", base + ".wav", command});
      // The noise of each utterance and level is seeded by both: reruns and
      // subsets hear the same noise.
      for (double snr : o.snrs) {
        const std::string noisy = base + "_snr" + std::to_string(int(snr)) + ".wav";
        std::mt19937 rng(std::uint32_t(std::hash<std::string>{}(key + std::to_string(snr))));
        if (!write_pcm(noisy, with_noise(clean, snr, rng)))
          return user_error(noisy + ": error: cannot write");
        items.push_back(
            {text, voices[v].name + " | " + std::to_string(int(snr)) + " dB", noisy, command});
      }
      return kExitDone;
    };
    for (const auto& text : commands)
      if (int c = synth(text, true); c != kExitDone) return c;
    for (const auto& text : offdomain)
      if (int c = synth(text, false); c != kExitDone) return c;
    std::cerr << "eval-speech: " << voices[v].name << ": " << std::exchange(synthesised, 0)
              << " synthesised, " << std::exchange(reused, 0) << " from the cache\n";
  }
  const auto script = std::filesystem::absolute(std::filesystem::path(o.out) / "script.txt");
  {
    std::ofstream s(script);
    for (const auto& item : items)
      s << "wav: " << std::filesystem::absolute(item.wav).string() << '\n';
  }
  kernel::CellOptions options;
  YAML::Node speech;
  speech["script"] = script.string();
  options.param_overrides["speech"] = speech;
  auto cell = kernel::Cell::open(*config, options);
  if (!cell) return user_error(cell.error());
  auto sio = (*cell)->get<SpeechIO>("speech");
  if (!sio) return user_error(sio.error());

  // Rows: each speaker, each synthesiser, all speakers; each at every noise level.
  std::map<std::string, Tally> commands_by, offdomain_by;
  std::vector<std::string> rows;
  auto add_row = [&](const std::string& row) {
    if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
  };
  for (const auto& group : {std::string("speaker"), std::string("synth"), std::string("all")})
    for (const auto& v : voices)
      for (const auto& c : conditions)
        add_row((group == "speaker" ? v.name
                 : group == "synth" ? v.argv[0] + " (all voices)"
                                    : std::string("all speakers")) +
                " | " + c);
  std::ofstream log(std::filesystem::path(o.out) / "results.tsv");
  log << "condition\tkind\tsaid\tstatus\tconfidence\theard\trule_acquired\twav\n";
  std::size_t done = 0;
  for (const auto& item : items) {
    auto u = (*sio)->listen();
    ++done;
    if (!u) return user_error(u.error());
    const bool heard = u->status == Utterance::Status::Heard;
    const std::string speaker = item.condition.substr(0, item.condition.find(" | "));
    const std::string noise = item.condition.substr(item.condition.find(" | ") + 3);
    const std::string synth = speaker.substr(0, speaker.find(' '));
    std::vector<std::string> keys = {item.condition, synth + " (all voices) | " + noise,
                                     "all speakers | " + noise};
    bool acquired = false;
    if (item.command) {
      const auto ref = words(item.text), hyp = words(heard ? u->text : "");
      acquired =
          heard && same_rule(nlu->understand(u->text, "en"), nlu->understand(item.text, "en"));
      for (const auto& key : keys) {
        Tally& t = commands_by[key];
        ++t.n;
        t.word_errors += edit_distance(ref, hyp);
        t.ref_words += ref.size();
        t.acquired += acquired;
        t.rejected += !heard;
      }
    } else {
      for (const auto& key : keys) {
        Tally& t = offdomain_by[key];
        ++t.n;
        t.rejected += !heard;
      }
    }
    log << item.condition << '\t' << (item.command ? "command" : "off-domain") << '\t' << item.text
        << '\t' << to_string(u->status) << '\t' << u->confidence << '\t' << u->text << '\t'
        << (item.command ? (acquired ? "yes" : "no") : "-") << '\t' << item.wav << '\n';
    if (!o.quiet)
      std::cerr << '[' << done << '/' << items.size() << "] " << item.condition << ": " << item.text
                << " -> " << to_string(u->status) << " " << u->text << '\n';
    else if (done % 20 == 0 || done == items.size())
      std::cerr << "eval-speech: " << done << '/' << items.size() << " decoded\n";
  }

  auto pct = [](std::size_t a, std::size_t b) { return b ? 100.0 * double(a) / double(b) : 0.0; };
  std::printf("%-40s %5s %7s %10s %9s | %5s %10s\n", "speaker | noise", "cmds", "WER %",
              "acquired %", "rejected %", "off", "rejected %");
  for (const auto& row : rows) {
    const Tally& c = commands_by[row];
    const Tally& off = offdomain_by[row];
    std::printf("%-40s %5zu %7.1f %10.1f %9.1f | %5zu %10.1f\n", row.c_str(), c.n,
                pct(c.word_errors, c.ref_words), pct(c.acquired, c.n), pct(c.rejected, c.n), off.n,
                pct(off.rejected, off.n));
  }
  std::printf("\nper-utterance results: %s\n",
              (std::filesystem::path(o.out) / "results.tsv").string().c_str());
  return kExitDone;
}

}  // namespace

void add_eval_speech_command(CLI::App& root) {
  auto o = std::make_shared<EvalOptions>();
  auto* cmd = root.add_subcommand("eval-speech",
                                  "Recognise synthesised commands (espeak-ng, flite; with noise): "
                                  "WER, rule acquisition, rejection");
  cmd->add_option("--config", o->config, "Cell config whose speech plugin is evaluated")
      ->check(CLI::ExistingFile);
  cmd->add_option("--commands", o->commands, "Commands to speak, one a line")
      ->check(CLI::ExistingFile);
  cmd->add_option("--offdomain", o->offdomain, "Off-domain sentences that must be rejected")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Folder for the WAVs and results.tsv");
  cmd->add_option("--snr", o->snrs, "Noise levels in dB SNR (besides clean)");
  std::string list;
  for (std::size_t i = 0; i < all_voices().size(); ++i)
    list += (i ? ", " : "") + std::to_string(i) + " " + all_voices()[i].name;
  cmd->add_option("--voice", o->voices, "Voices to use (default all): " + list);
  cmd->add_option("--synth", o->synth, "Synthesisers to use")
      ->check(CLI::IsMember({"espeak", "flite", "all"}));
  cmd->add_option("--limit", o->limit, "Only the first N commands and N off-domain sentences");
  cmd->add_option("--cache", o->cache,
                  "Folder of synthesised WAVs kept across runs (default OUT/cache)");
  cmd->add_flag("--quiet", o->quiet, "Do not print each utterance on stderr");
  cmd->callback([o] { finish(evaluate(*o)); });
}

}  // namespace sortcell::cli
