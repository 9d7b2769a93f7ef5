// sortcell listen [--config CFG] [--wav FILE] [--json]: one utterance from the
// cell's SpeechIO (capture device, or a WAV file) and what it means.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/speech_io.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::cli {
namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

struct ListenOptions {
  std::string config = kernel::default_config_path("fruit_cell_speech.yaml").string();
  std::string wav;
  bool json = false;
};

int listen(const ListenOptions& o) {
  auto config = kernel::load_cell_config(o.config);
  if (!config) return user_error(config.error());
  kernel::CellOptions options;
  if (!o.wav.empty()) {
    YAML::Node speech;
    speech["input"] = std::filesystem::absolute(o.wav).string();
    options.param_overrides["speech"] = speech;
  }
  auto cell = kernel::Cell::open(*config, options);
  if (!cell) return user_error(cell.error());
  auto speech = (*cell)->get<SpeechIO>("speech");
  if (!speech) return user_error(speech.error());
  auto nlu = understanding::Understanding::load(understanding::default_lexicon_dir());
  if (!nlu) return user_error(nlu.error());

  auto heard = (*speech)->listen();
  if (!heard) return user_error(heard.error());
  const Utterance& u = *heard;
  // Closed (the file or stream ended) reads as silence: nothing was said.
  const char* status = u.status == Utterance::Status::Heard      ? "heard"
                       : u.status == Utterance::Status::Rejected ? "rejected"
                                                                 : "silence";
  const bool has_text = u.status == Utterance::Status::Heard;
  std::string parse = "null";
  if (has_text)
    parse = understanding::command_to_json(nlu->understand(u.text, u.language.empty() ? "auto" : u.language));
  if (o.json) {
    char confidence[32];
    std::snprintf(confidence, sizeof confidence, "%.3f", u.confidence);
    std::cout << "{\"status\": " << json_string(status)
              << ", \"text\": " << (has_text ? json_string(u.text) : "null")
              << ", \"confidence\": " << confidence << ", \"parse\": " << parse << "}\n";
  } else {
    std::printf("%s (confidence %.2f)%s%s\n", status, u.confidence, has_text ? ": " : "",
                has_text ? u.text.c_str() : "");
    if (has_text) std::cout << parse << '\n';
  }
  return kExitDone;
}

}  // namespace

void add_listen_command(CLI::App& root) {
  auto o = std::make_shared<ListenOptions>();
  auto* cmd = root.add_subcommand("listen", "Listen for one command and print what was heard");
  cmd->add_option("--config", o->config, "Cell config (default: configs/fruit_cell_speech.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wav", o->wav, "Recognise this WAV (or 16 kHz .raw) file instead of the microphone")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "Print {status, text, confidence, parse} as JSON");
  cmd->callback([o] { finish(listen(*o)); });
}

}  // namespace sortcell::cli
