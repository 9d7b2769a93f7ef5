// sortcell say TEXT... [--wav OUT] [--lang auto|en|zh] [--config CFG]: the cell's
// voice, to the audio device or to a WAV file.
#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/speech_io.hpp"

namespace sortcell::cli {
namespace {

struct SayOptions {
  std::string config = kernel::default_config_path("fruit_cell_speech.yaml").string();
  std::string wav, lang = "auto";
  std::vector<std::string> text;
};

bool has_cjk(const std::string& s) {
  for (unsigned char c : s)
    if (c >= 0xE3 && c <= 0xE9) return true;  // lead byte of U+3000..U+9FFF
  return false;
}

int say(const SayOptions& o) {
  auto config = kernel::load_cell_config(o.config);
  if (!config) return user_error(config.error());
  kernel::CellOptions options;
  if (!o.wav.empty()) {
    YAML::Node speech;
    speech["speak_to"] = "wav";
    speech["wav_out"] = std::filesystem::absolute(o.wav).string();
    options.param_overrides["speech"] = speech;
  }
  auto cell = kernel::Cell::open(*config, options);
  if (!cell) return user_error(cell.error());
  auto speech = (*cell)->get<SpeechIO>("speech");
  if (!speech) return user_error(speech.error());
  std::string text;
  for (const auto& word : o.text) text += (text.empty() ? "" : " ") + word;
  const std::string lang = o.lang != "auto" ? o.lang : has_cjk(text) ? "zh" : "en";
  if (auto said = (*speech)->say(text, lang); !said) return user_error(said.error());
  return kExitDone;
}

}  // namespace

void add_say_command(CLI::App& root) {
  auto o = std::make_shared<SayOptions>();
  auto* cmd = root.add_subcommand("say", "Say a text with the cell's voice");
  cmd->add_option("text", o->text, "What to say")->required();
  cmd->add_option("--wav", o->wav, "Write the speech to this WAV file instead of playing it");
  cmd->add_option("--lang", o->lang, "auto (CJK text is Chinese), en or zh")
      ->check(CLI::IsMember({"auto", "en", "zh"}));
  cmd->add_option("--config", o->config, "Cell config (default: configs/fruit_cell_speech.yaml)")
      ->check(CLI::ExistingFile);
  cmd->callback([o] { finish(say(*o)); });
}

}  // namespace sortcell::cli
