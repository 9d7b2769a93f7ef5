#include "voice.hpp"

#include <espeak-ng/speak_lib.h>
#include <pulse/error.h>
#include <pulse/simple.h>

#include <cstring>
#include <mutex>

namespace sortcell::speech {
namespace {

std::mutex g_espeak_mutex;
int g_espeak_rate = 0;  // sample rate once espeak-ng is initialised

int collect(short* wav, int count, espeak_EVENT* events) {
  if (wav && count > 0 && events && events->user_data) {
    auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
    out->insert(out->end(), wav, wav + count);
  }
  return 0;  // continue
}

pa_sample_spec spec(int rate) {
  pa_sample_spec s{};
  s.format = PA_SAMPLE_S16LE;
  s.channels = 1;
  s.rate = std::uint32_t(rate);
  return s;
}

}  // namespace

Result<Audio> synthesise(const std::string& text, const VoiceSettings& settings) {
  std::lock_guard lock(g_espeak_mutex);
  if (g_espeak_rate <= 0) {
    g_espeak_rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                      espeakINITIALIZE_DONT_EXIT);
    if (g_espeak_rate <= 0) return make_error("espeak-ng could not start (is espeak-ng-data installed?)");
    espeak_SetSynthCallback(collect);
  }
  if (espeak_SetVoiceByName(settings.voice.c_str()) != EE_OK)
    return make_error("espeak-ng has no voice '" + settings.voice +
                      "' (espeak-ng --voices lists them)");
  espeak_SetParameter(espeakRATE, settings.rate, 0);
  espeak_SetParameter(espeakPITCH, settings.pitch, 0);
  Audio audio;
  audio.sample_rate = g_espeak_rate;
  const espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8, nullptr, &audio.samples);
  if (err != EE_OK || espeak_Synchronize() != EE_OK)
    return make_error("espeak-ng could not speak the text");
  return audio;
}

Status play(const Audio& audio) {
  const pa_sample_spec s = spec(audio.sample_rate);
  int error = 0;
  pa_simple* out = pa_simple_new(nullptr, "sortcell", PA_STREAM_PLAYBACK, nullptr, "speech", &s,
                                 nullptr, nullptr, &error);
  if (!out)
    return make_error(std::string("no audio output device (PulseAudio: ") + pa_strerror(error) +
                      "); write speech to WAV files instead (parameter speak_to: wav)");
  Status status;
  if (pa_simple_write(out, audio.samples.data(), audio.samples.size() * 2, &error) < 0 ||
      pa_simple_drain(out, &error) < 0)
    status = make_error(std::string("audio output failed: ") + pa_strerror(error));
  pa_simple_free(out);
  return status;
}

Result<std::unique_ptr<Microphone>> Microphone::open() {
  const pa_sample_spec s = spec(kDecoderRate);
  int error = 0;
  std::unique_ptr<Microphone> mic(new Microphone());
  mic->stream_ = pa_simple_new(nullptr, "sortcell", PA_STREAM_RECORD, nullptr, "commands", &s,
                               nullptr, nullptr, &error);
  if (!mic->stream_)
    return make_error(std::string("no audio capture device (PulseAudio: ") + pa_strerror(error) +
                      "); give a WAV file (--wav FILE, parameter input) or a script instead");
  return mic;
}

Microphone::~Microphone() {
  if (stream_) pa_simple_free(stream_);
}

Status Microphone::read(std::int16_t* samples, std::size_t count) {
  int error = 0;
  if (pa_simple_read(stream_, samples, count * 2, &error) < 0)
    return make_error(std::string("audio capture failed: ") + pa_strerror(error));
  return {};
}

}  // namespace sortcell::speech
