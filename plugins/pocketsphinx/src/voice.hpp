// Speech out with libespeak-ng, and the sound devices (PulseAudio) for both
// directions. Without a sound server, device calls fail with a clear message.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "audio.hpp"
#include "sortcell/result.hpp"

struct pa_simple;

namespace sortcell::speech {

struct VoiceSettings {
  std::string voice = "en-us";  // an espeak-ng voice name: en-us, en-gb, cmn, en-us+f3, ...
  int rate = 160;               // words per minute (80..450)
  int pitch = 50;               // 0..100
};

// Synthesises UTF-8 text. Thread-safe; espeak-ng itself is one per process.
Result<Audio> synthesise(const std::string& text, const VoiceSettings& settings);

// Plays audio on the default output device.
Status play(const Audio& audio);

// The default capture device at 16 kHz mono.
class Microphone {
 public:
  static Result<std::unique_ptr<Microphone>> open();
  ~Microphone();
  Microphone(const Microphone&) = delete;
  Microphone& operator=(const Microphone&) = delete;
  // Blocks until `count` samples have been read (about count / 16000 s).
  Status read(std::int16_t* samples, std::size_t count);

 private:
  Microphone() = default;
  ::pa_simple* stream_ = nullptr;
};

}  // namespace sortcell::speech
