#include "capture.hpp"

#include <utility>

namespace sortcell::speech {

Capture::Capture(Source source, VadOptions vad)
    : source_(std::move(source)), vad_options_(vad), thread_([this] { run(); }) {}

Capture::~Capture() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  thread_.join();
}

void Capture::run() {
  Vad vad(vad_options_);
  std::vector<std::int16_t> chunk(kDecoderRate / 10);  // 100 ms
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stop_) return;
    }
    auto read = source_(chunk.data(), chunk.size());
    std::lock_guard lock(mutex_);
    if (!read || read->ended) {
      if (!read) error_ = read.message();
      if (vad.flush()) utterances_.push_back(vad.take());
      ended_ = true;
      changed_.notify_all();
      return;
    }
    if (vad.feed(chunk.data(), read->samples)) utterances_.push_back(vad.take());
    samples_heard_ += read->samples;
    in_speech_ = vad.in_speech();
    changed_.notify_all();
  }
}

Result<Captured> Capture::pop_locked() {
  Captured c;
  if (!utterances_.empty()) {
    c.kind = Captured::Kind::Utterance;
    c.samples = std::move(utterances_.front());
    utterances_.pop_front();
    return c;
  }
  if (error_) return make_error(*std::exchange(error_, std::nullopt));
  if (ended_) c.kind = Captured::Kind::Ended;
  return c;
}

Result<Captured> Capture::take() {
  std::lock_guard lock(mutex_);
  return pop_locked();
}

Result<Captured> Capture::wait(double timeout, const std::function<bool()>& give_up) {
  std::unique_lock lock(mutex_);
  const std::size_t start = samples_heard_;
  const auto limit = std::size_t(timeout * kDecoderRate);
  changed_.wait(lock, [&] {
    return !utterances_.empty() || ended_ || error_ ||
           (!in_speech_ && samples_heard_ - start >= limit) || give_up();
  });
  return pop_locked();
}

}  // namespace sortcell::speech
