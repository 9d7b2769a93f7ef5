// Live audio cut into utterances by a thread of its own, so that what is said
// while the caller is busy (the arm moves) is kept until it is asked for.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "audio.hpp"
#include "sortcell/result.hpp"

namespace sortcell::speech {

// One read of a live source: samples written, or the end of the stream.
struct Chunk {
  std::size_t samples = 0;  // may be 0 when nothing has arrived yet
  bool ended = false;
};
// Fills up to `count` samples; returns soon (about one chunk of audio) so that
// the thread can notice a stop.
using Source = std::function<Result<Chunk>(std::int16_t* out, std::size_t count)>;

struct Captured {
  enum class Kind { Utterance, Nothing, Ended };
  Kind kind = Kind::Nothing;
  std::vector<std::int16_t> samples;  // of an Utterance, 16 kHz
};

class Capture {
 public:
  Capture(Source source, VadOptions vad);
  ~Capture();  // stops the thread and joins it
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  // The oldest finished utterance, without waiting: Nothing when none is
  // finished yet, Ended when the source has ended and nothing is left.
  Result<Captured> take();
  // Waits for a finished utterance. Nothing when `timeout` seconds of audio
  // arrive without speech or `give_up()` turns true (checked after every chunk).
  Result<Captured> wait(double timeout, const std::function<bool()>& give_up);

 private:
  void run();
  Result<Captured> pop_locked();

  Source source_;
  VadOptions vad_options_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<std::int16_t>> utterances_;
  std::size_t samples_heard_ = 0;
  bool in_speech_ = false, ended_ = false, stop_ = false;
  std::optional<std::string> error_;
  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace sortcell::speech
