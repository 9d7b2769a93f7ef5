#include "audio.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <fstream>
#include <numbers>
#include <system_error>
#include <unsupported/Eigen/FFT>

namespace sortcell::speech {
namespace {

std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint16_t le16(const unsigned char* p) { return std::uint16_t(p[0] | p[1] << 8); }

Result<std::vector<unsigned char>> slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(file.string() + ": error: cannot open audio file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  return bytes;
}

std::int16_t clamp16(double v) {
  return std::int16_t(std::lround(std::clamp(v, -32768.0, 32767.0)));
}

void put32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
}
void put16(std::string& out, std::uint16_t v) {
  out.push_back(char(v & 0xff));
  out.push_back(char(v >> 8));
}

// E1(x), the exponential integral, for x > 0.
double expint_e1(double x) { return -std::expint(-x); }

}  // namespace

Result<Audio> read_wav(const std::filesystem::path& file) {
  auto bytes = slurp(file);
  if (!bytes) return bytes.error();
  const auto& b = *bytes;
  const std::string where = file.string() + ": error: ";
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 ||
      std::memcmp(b.data() + 8, "WAVE", 4) != 0)
    return make_error(where + "not a RIFF/WAVE file (expected 'RIFF....WAVE' at the start)");

  int format = 0, channels = 0, rate = 0, bits = 0;
  const unsigned char* data = nullptr;
  std::size_t data_size = 0;
  for (std::size_t pos = 12; pos + 8 <= b.size();) {
    const std::uint32_t size = le32(&b[pos + 4]);
    const std::size_t body = pos + 8;
    const std::size_t avail = std::min<std::size_t>(size, b.size() - body);
    if (std::memcmp(&b[pos], "fmt ", 4) == 0 && avail >= 16) {
      format = le16(&b[body]);
      channels = le16(&b[body + 2]);
      rate = int(le32(&b[body + 4]));
      bits = le16(&b[body + 14]);
      if (format == 0xFFFE && avail >= 26) format = le16(&b[body + 24]);  // extensible
    } else if (std::memcmp(&b[pos], "data", 4) == 0) {
      data = &b[body];
      data_size = avail;  // streamed WAVs may give a size past the end
    }
    pos = body + size + (size & 1u);
  }
  if (format == 0) return make_error(where + "no 'fmt ' chunk");
  if (!data) return make_error(where + "no 'data' chunk");
  const bool pcm = format == 1 && (bits == 8 || bits == 16 || bits == 24 || bits == 32);
  const bool flt = format == 3 && bits == 32;
  if (!pcm && !flt)
    return make_error(where + "unsupported sample format " + std::to_string(format) + " with " +
                      std::to_string(bits) + " bits (expected integer PCM or 32-bit float)");
  if (channels < 1 || rate < 1000 || rate > 384000)
    return make_error(where + "implausible header: " + std::to_string(channels) + " channels at " +
                      std::to_string(rate) + " Hz");

  const std::size_t width = std::size_t(bits / 8);
  const std::size_t frames = data_size / (width * std::size_t(channels));
  Audio audio;
  audio.sample_rate = rate;
  audio.samples.resize(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    double sum = 0.0;
    for (int c = 0; c < channels; ++c) {
      const unsigned char* p = data + (i * std::size_t(channels) + std::size_t(c)) * width;
      double v = 0.0;
      if (flt) {
        float f;
        std::memcpy(&f, p, 4);
        v = double(f) * 32768.0;
      } else if (bits == 8) {
        v = (double(p[0]) - 128.0) * 256.0;
      } else if (bits == 16) {
        v = double(std::int16_t(le16(p)));
      } else if (bits == 24) {
        std::int32_t s = std::int32_t(p[0] << 8 | p[1] << 16 | p[2] << 24) >> 8;
        v = double(s) / 256.0;
      } else {
        v = double(std::int32_t(le32(p))) / 65536.0;
      }
      sum += v;
    }
    audio.samples[i] = clamp16(sum / channels);
  }
  return audio;
}

Result<Audio> read_raw(const std::filesystem::path& file, int sample_rate) {
  auto bytes = slurp(file);
  if (!bytes) return bytes.error();
  Audio audio;
  audio.sample_rate = sample_rate;
  audio.samples.resize(bytes->size() / 2);
  for (std::size_t i = 0; i < audio.samples.size(); ++i)
    audio.samples[i] = std::int16_t(le16(&(*bytes)[2 * i]));
  return audio;
}

Result<Audio> read_audio(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".raw" || ext == ".pcm") return read_raw(file);
  return read_wav(file);
}

Status write_wav(const std::filesystem::path& file, const Audio& audio) {
  const std::uint32_t bytes = std::uint32_t(audio.samples.size() * 2);
  std::string out;
  out.reserve(44 + bytes);
  out += "RIFF";
  put32(out, 36 + bytes);
  out += "WAVEfmt ";
  put32(out, 16);
  put16(out, 1);  // PCM
  put16(out, 1);  // mono
  put32(out, std::uint32_t(audio.sample_rate));
  put32(out, std::uint32_t(audio.sample_rate) * 2);
  put16(out, 2);
  put16(out, 16);
  out += "data";
  put32(out, bytes);
  for (std::int16_t s : audio.samples) put16(out, std::uint16_t(s));

  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  const auto tmp = std::filesystem::path(file.string() + ".tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return make_error(file.string() + ": error: cannot write (" + tmp.string() + ")");
    f.write(out.data(), std::streamsize(out.size()));
    if (!f.flush()) {
      std::filesystem::remove(tmp, ec);
      return make_error(file.string() + ": error: write failed");
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return make_error(file.string() + ": error: cannot replace the file: " + ec.message());
  }
  return {};
}

Audio resample(const Audio& audio, int rate) {
  if (audio.sample_rate == rate || audio.samples.empty()) {
    Audio same = audio;
    same.sample_rate = rate;
    return same;
  }
  const double ratio = double(rate) / audio.sample_rate;
  const double cutoff = std::min(1.0, ratio) * 0.95;  // of the input's Nyquist, with a margin
  constexpr int kHalfTaps = 16;                       // zero crossings each side
  const double half_width = kHalfTaps / cutoff;       // in input samples
  const auto n_in = std::ptrdiff_t(audio.samples.size());
  Audio out;
  out.sample_rate = rate;
  out.samples.resize(std::size_t(std::floor(double(n_in) * ratio)));
  for (std::size_t j = 0; j < out.samples.size(); ++j) {
    const double t = double(j) / ratio;
    const auto lo = std::max<std::ptrdiff_t>(0, std::ptrdiff_t(std::ceil(t - half_width)));
    const auto hi = std::min<std::ptrdiff_t>(n_in - 1, std::ptrdiff_t(std::floor(t + half_width)));
    double acc = 0.0;
    for (std::ptrdiff_t k = lo; k <= hi; ++k) {
      const double x = (t - double(k)) * cutoff;
      const double sinc = x == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
      const double w =
          0.5 + 0.5 * std::cos(std::numbers::pi * (t - double(k)) / half_width);  // Hann
      acc += audio.samples[std::size_t(k)] * sinc * w;
    }
    out.samples[j] = clamp16(acc * cutoff);
  }
  return out;
}

std::vector<std::int16_t> denoise_mmse(const std::vector<std::int16_t>& samples, int sample_rate,
                                       const DenoiseOptions& o) {
  // 32 ms frames (512 samples at 16 kHz), a quarter of that apart.
  std::size_t n = 1;
  while (double(n) < 0.032 * sample_rate) n <<= 1;
  const std::size_t hop = n / 4, bins = n / 2 + 1;
  if (samples.size() < 2 * n) return samples;
  // Mirrored at both ends, so that every sample lies under four whole frames.
  std::vector<double> x;
  x.reserve(samples.size() + 3 * n);
  for (std::size_t i = n; i > 0; --i) x.push_back(samples[i]);
  x.insert(x.end(), samples.begin(), samples.end());
  for (std::size_t i = 0; i < n || (x.size() - n) % hop != 0; ++i)
    x.push_back(samples[samples.size() - 2 - (i % (samples.size() - 1))]);
  std::vector<double> window(n);
  for (std::size_t i = 0; i < n; ++i)
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * double(i) / double(n));  // periodic
  const std::size_t frames = (x.size() - n) / hop + 1;

  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);  // the overlap-add below divides by n
  std::vector<std::vector<std::complex<double>>> spectra(frames);
  std::vector<double> frame_power(frames, 0.0);
  for (std::size_t l = 0; l < frames; ++l) {
    std::vector<std::complex<double>> in(n), a;
    for (std::size_t i = 0; i < n; ++i) in[i] = x[l * hop + i] * window[i];
    fft.fwd(a, in);
    a.resize(bins);
    for (const auto& y : a) frame_power[l] += std::norm(y);
    spectra[l] = std::move(a);
  }

  // The first noise estimate: the mean periodogram of the frames within
  // `quiet_db` of the quietest ones (the 5th percentile of frame power). Noise
  // frames lie within a dB or two of each other; where the quiet frames are
  // digital silence (clean synthesised speech), weak speech stays out of it.
  std::vector<double> sorted = frame_power;
  std::sort(sorted.begin(), sorted.end());
  const double limit = sorted[frames / 20] * std::pow(10.0, o.quiet_db / 10.0);
  const std::size_t most = std::max<std::size_t>(1, std::size_t(o.quiet_fraction * double(frames)));
  std::vector<double> noise(bins, 0.0);
  std::size_t quiet = 0;
  for (std::size_t l = 0; l < frames && quiet < most; ++l) {
    if (frame_power[l] > limit) continue;
    for (std::size_t k = 0; k < bins; ++k) noise[k] += std::norm(spectra[l][k]);
    ++quiet;
  }
  const double tiny = 1e-2 * double(n);  // well below one LSB of noise
  for (auto& v : noise) v = std::max(v / double(quiet), tiny);
  // Nothing to remove: the quiet frames lie far below the speech (the louder
  // half of the frames), where the acoustic model copes on its own.
  double noise_total = 0.0, loud_total = 0.0;
  for (double v : noise) noise_total += v;
  for (std::size_t l = frames / 2; l < frames; ++l) loud_total += sorted[l];
  loud_total /= double(frames - frames / 2);
  if (10.0 * std::log10(loud_total / noise_total) > o.skip_snr_db) return samples;

  const double gain_floor = std::pow(10.0, o.floor_db / 20.0);
  const double prior_floor = std::pow(10.0, o.min_prior_snr_db / 10.0);
  std::vector<double> last_amp2(bins, 0.0);
  std::vector<double> out(x.size(), 0.0), norm(x.size(), 0.0);
  for (std::size_t l = 0; l < frames; ++l) {
    auto& y = spectra[l];
    // Frames near the noise level refine the estimate (slowly changing noise).
    double noise_power = 0.0;
    for (double v : noise) noise_power += v;
    if (frame_power[l] < 2.0 * noise_power)
      for (std::size_t k = 0; k < bins; ++k)
        noise[k] = std::max(tiny, 0.95 * noise[k] + 0.05 * std::norm(y[k]));
    for (std::size_t k = 0; k < bins; ++k) {
      const double gamma = std::norm(y[k]) / noise[k];  // a-posteriori SNR
      const double ml = std::max(gamma - 1.0, 0.0);
      const double xi = std::max(
          prior_floor, l == 0 ? o.smoothing + (1.0 - o.smoothing) * ml
                              : o.smoothing * last_amp2[k] / noise[k] + (1.0 - o.smoothing) * ml);
      const double v = std::max(xi * gamma / (1.0 + xi), 1e-10);
      double gain = xi / (1.0 + xi) * std::exp(0.5 * expint_e1(v));
      gain = std::clamp(gain, gain_floor, 1.0);
      y[k] *= gain;
      last_amp2[k] = std::norm(y[k]);
    }
    std::vector<std::complex<double>> spectrum(n), full;
    for (std::size_t k = 0; k < bins; ++k) spectrum[k] = y[k];
    for (std::size_t k = bins; k < n; ++k) spectrum[k] = std::conj(y[n - k]);
    fft.inv(full, spectrum);
    for (std::size_t i = 0; i < n; ++i) {
      out[l * hop + i] += full[i].real() / double(n) * window[i];
      norm[l * hop + i] += window[i] * window[i];
    }
  }
  std::vector<std::int16_t> result(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) result[i] = clamp16(out[n + i] / norm[n + i]);
  return result;
}

double energy_db(const std::int16_t* samples, std::size_t count) {
  if (count == 0) return -90.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += double(samples[i]) * double(samples[i]);
  const double rms = std::sqrt(sum / double(count)) / 32768.0;
  return std::max(-90.0, 20.0 * std::log10(std::max(rms, 1e-9)));
}

Vad::Vad(VadOptions options, int sample_rate)
    : options_(options), rate_(sample_rate), frame_len_(std::size_t(sample_rate / 100)) {}

void Vad::prime(const std::vector<std::int16_t>& samples) {
  std::vector<double> energies;
  for (std::size_t i = 0; i + frame_len_ <= samples.size(); i += frame_len_)
    energies.push_back(energy_db(&samples[i], frame_len_));
  if (energies.empty()) return;
  auto nth = energies.begin() + std::ptrdiff_t(energies.size() / 10);
  std::nth_element(energies.begin(), nth, energies.end());
  floor_db_ = *nth;
  floor_set_ = true;
}

bool Vad::feed(const std::int16_t* samples, std::size_t count) {
  pending_.insert(pending_.end(), samples, samples + count);
  std::size_t used = 0;
  while (!done_ && used + frame_len_ <= pending_.size()) {
    frame(&pending_[used]);
    used += frame_len_;
  }
  pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(used));
  return done_;
}

void Vad::frame(const std::int16_t* f) {
  const double e = energy_db(f, frame_len_);
  consumed_ += frame_len_;
  if (!floor_set_) {
    floor_db_ = e;
    floor_set_ = true;
  }
  // The floor falls at once and rises by 1 dB a second: speech never lifts it far.
  floor_db_ = e < floor_db_ ? e : floor_db_ + 0.01;
  const bool speech = e > floor_db_ + options_.threshold_db && e > options_.min_level_db;
  const int frames_per_s = rate_ / int(frame_len_);
  const auto pad = std::size_t(options_.padding * rate_);

  if (state_ == State::Speech) {
    utterance_.insert(utterance_.end(), f, f + frame_len_);
    quiet_frames_ = speech ? 0 : quiet_frames_ + 1;
    const bool ended = quiet_frames_ >= int(options_.end_silence * frames_per_s);
    const bool too_long = double(utterance_.size()) > options_.max_utterance * rate_;
    if (ended || too_long) {
      // Keep `padding` of the trailing silence, drop the rest.
      const std::size_t trailing = std::size_t(quiet_frames_) * frame_len_;
      const std::size_t drop = trailing > pad ? trailing - pad : 0;
      utterance_.resize(utterance_.size() - drop);
      done_ = true;
    }
    return;
  }
  history_.insert(history_.end(), f, f + frame_len_);
  if (speech) {
    ++speech_frames_;
    state_ = State::Onset;
  } else if (state_ == State::Onset) {
    speech_frames_ = std::max(0, speech_frames_ - 2);  // short blips do not add up
    if (speech_frames_ == 0) state_ = State::Quiet;
  }
  const std::size_t onset_len = std::size_t(speech_frames_) * frame_len_;
  const std::size_t keep = pad + onset_len + std::size_t(options_.min_speech * rate_) + frame_len_;
  if (history_.size() > 4 * keep)
    history_.erase(history_.begin(), history_.end() - std::ptrdiff_t(keep));
  if (state_ == State::Onset && speech_frames_ >= int(options_.min_speech * frames_per_s)) {
    // Start the utterance `padding` before the first speech frame of the onset.
    const std::size_t want = std::min(history_.size(), onset_len + pad);
    utterance_.assign(history_.end() - std::ptrdiff_t(want), history_.end());
    begin_ = consumed_ - want;
    history_.clear();
    state_ = State::Speech;
    quiet_frames_ = 0;
  }
}

bool Vad::flush() {
  if (state_ == State::Speech) done_ = true;
  return done_;
}

std::vector<std::int16_t> Vad::take() {
  std::vector<std::int16_t> out;
  if (done_) {
    out.swap(utterance_);
    last_begin_ = begin_;
    last_end_ = begin_ + out.size();
  }
  utterance_.clear();
  state_ = State::Quiet;
  speech_frames_ = quiet_frames_ = 0;
  done_ = false;
  return out;
}

std::vector<std::int16_t> speech_span(const Audio& audio, const VadOptions& options) {
  Vad vad(options, audio.sample_rate);
  vad.prime(audio.samples);
  std::size_t begin = audio.samples.size(), end = 0;
  auto note = [&] {
    if (vad.take().empty()) return;
    begin = std::min(begin, vad.last_begin());
    end = std::max(end, vad.last_end());
  };
  const std::size_t chunk = std::size_t(audio.sample_rate / 100);
  for (std::size_t pos = 0; pos < audio.samples.size(); pos += chunk) {
    const std::size_t n = std::min(chunk, audio.samples.size() - pos);
    if (vad.feed(&audio.samples[pos], n)) note();
  }
  if (vad.flush()) note();
  if (end <= begin) return {};
  end = std::min(audio.samples.size(), end);
  return {audio.samples.begin() + std::ptrdiff_t(begin),
          audio.samples.begin() + std::ptrdiff_t(end)};
}

}  // namespace sortcell::speech
