// Audio buffers, WAV files, resampling and voice activity detection.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sortcell/result.hpp"

namespace sortcell::speech {

inline constexpr int kDecoderRate = 16000;  // what the en-us acoustic model expects

struct Audio {
  int sample_rate = kDecoderRate;
  std::vector<std::int16_t> samples;  // mono
  double seconds() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

// Reads a RIFF/WAVE file of 8/16/24/32-bit integer or 32-bit float PCM, any
// channel count (mixed down to mono) and any sample rate.
Result<Audio> read_wav(const std::filesystem::path& file);
// Headerless 16-bit little-endian mono samples at `sample_rate`.
Result<Audio> read_raw(const std::filesystem::path& file, int sample_rate = kDecoderRate);
// Either of the above, by extension (.raw/.pcm are headerless).
Result<Audio> read_audio(const std::filesystem::path& file);
// Writes 16-bit mono PCM. Writes to a temporary file first, so a failed write
// never leaves a truncated file in place of a good one.
Status write_wav(const std::filesystem::path& file, const Audio& audio);

// Band-limited (windowed-sinc) resampling to `rate`.
Audio resample(const Audio& audio, int rate);

// Energy-based voice activity detection on 10 ms frames. The noise floor is
// tracked (falls at once, rises slowly), so the detector follows the room;
// speech is a frame `threshold_db` above the floor and above `min_level_db`.
struct VadOptions {
  double threshold_db = 10.0;   // above the noise floor
  double min_level_db = -55.0;  // dBFS: quieter frames are never speech
  double min_speech = 0.15;     // s of speech before an utterance starts
  double end_silence = 0.6;     // s of non-speech that ends an utterance
  double padding = 0.25;        // s kept before the onset and after the end
  double max_utterance = 15.0;  // s: an utterance is cut here at the latest
};

class Vad {
 public:
  explicit Vad(VadOptions options = {}, int sample_rate = kDecoderRate);

  // Sets the floor from a whole recording (its 10th-percentile frame energy),
  // for files where the speech may start at the first sample.
  void prime(const std::vector<std::int16_t>& samples);

  // Feeds samples; returns true when an utterance has ended. Then take() gives
  // it (with padding) and the detector starts over, keeping the floor.
  bool feed(const std::int16_t* samples, std::size_t count);
  // Ends the input: true if an utterance was in progress (take() gives it).
  bool flush();
  std::vector<std::int16_t> take();

  bool in_speech() const { return state_ == State::Speech; }
  // Where the last taken utterance lay in the whole input, in samples.
  std::size_t last_begin() const { return last_begin_; }
  std::size_t last_end() const { return last_end_; }
  double noise_floor_db() const { return floor_db_; }

 private:
  enum class State { Quiet, Onset, Speech };
  void frame(const std::int16_t* frame);

  VadOptions options_;
  int rate_;
  std::size_t frame_len_;
  std::vector<std::int16_t> pending_;  // samples not yet a whole frame
  std::vector<std::int16_t> history_;  // recent audio (padding before the onset)
  std::vector<std::int16_t> utterance_;
  State state_ = State::Quiet;
  bool floor_set_ = false;
  double floor_db_ = -90.0;
  int speech_frames_ = 0;  // consecutive-ish speech frames during onset
  int quiet_frames_ = 0;   // trailing non-speech frames during speech
  bool done_ = false;
  std::size_t consumed_ = 0;  // samples of whole frames seen
  std::size_t begin_ = 0, last_begin_ = 0, last_end_ = 0;
};

// Noise reduction before feature extraction: the MMSE log-spectral amplitude
// estimator (Ephraim & Malah 1985) with the decision-directed a-priori SNR, on
// 32 ms Hann frames with 75 % overlap. The noise spectrum is the mean
// periodogram of the quiet frames (those within `quiet_db` of the 5th
// percentile of frame power, at most `quiet_fraction` of all: a turn or an
// utterance always holds some, the VAD keeps padding around the speech),
// updated in frames that stay near the noise level; the gain never falls below
// `floor_db`, so what is left of the noise stays smooth and spectrally like the
// original, not "musical". Audio whose quiet frames lie more than
// `skip_snr_db` below its louder half (clean audio) is returned unchanged.
struct DenoiseOptions {
  double floor_db = -30.0;        // lowest gain
  double smoothing = 0.98;        // decision-directed weight of the last frame's estimate
  double min_prior_snr_db = -25;  // a-priori SNR floor
  double quiet_db = 6.0;          // noise frames: this close to the quietest
  double quiet_fraction = 0.5;    // and at most this share of the frames
  double skip_snr_db = 40.0;      // cleaner than this: nothing to do
};
std::vector<std::int16_t> denoise_mmse(const std::vector<std::int16_t>& samples,
                                       int sample_rate = kDecoderRate,
                                       const DenoiseOptions& options = {});

// Frame energy in dBFS of 16-bit samples (-90 for digital silence).
double energy_db(const std::int16_t* samples, std::size_t count);

// The speech of a whole recording (one turn): from the first onset to the end
// of the last utterance, with padding. Empty when the recording holds no speech.
std::vector<std::int16_t> speech_span(const Audio& audio, const VadOptions& options);

}  // namespace sortcell::speech
