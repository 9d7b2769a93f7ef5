// Where CAN frames go: a replaceable transport. SocketCAN is a thin layer over
// the kernel's raw CAN socket; a socketpair carries the same 16-byte frames
// between two ends in one process (tests, simulated drives); a logging
// decorator writes every frame as a candump log line.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "sortcell/canopen/protocol.hpp"
#include "sortcell/clock.hpp"
#include "sortcell/result.hpp"

namespace sortcell::canopen {

class CanTransport {
 public:
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  virtual ~CanTransport();

  virtual Status send(const Frame& frame) = 0;
  // The next frame, or nullopt when none arrived within `timeout_s` (on the transport's clock).
  virtual Result<std::optional<Frame>> receive(double timeout_s) = 0;
  virtual std::string name() const = 0;  // interface name for messages and logs
};

// A raw CAN socket bound to `interface` (can0, vcan0). Fails with a message that
// says plainly when the kernel has no CAN support (address family not supported).
// It waits on wall time: a real bus runs on the real clock.
Result<std::unique_ptr<CanTransport>> open_socketcan(const std::string& interface);

// One end of an AF_UNIX socketpair carrying struct can_frame. While it waits
// for a frame it runs `idle(remaining)`: the other end's chance to act (e.g. a
// simulated network advancing the simulated clock). Without one it waits on
// the clock in small slices.
class SocketPairEnd final : public CanTransport {
 public:
  using Idle = std::function<void(double max_seconds)>;
  SocketPairEnd(int fd, Clock& clock, std::string name);
  ~SocketPairEnd() override;

  Status send(const Frame& frame) override;
  Result<std::optional<Frame>> receive(double timeout_s) override;
  std::string name() const override { return name_; }

  // Reads a frame if one is waiting, without waiting.
  Result<std::optional<Frame>> poll();
  void set_idle(Idle idle) { idle_ = std::move(idle); }

 private:
  int fd_;
  Clock& clock_;
  std::string name_;
  Idle idle_;
};

struct SocketPair {
  std::unique_ptr<SocketPairEnd> a, b;
};
Result<SocketPair> make_socketpair(Clock& clock);

// Writes every frame sent and received as a candump -l line,
// "(seconds) iface 123#DEADBEEF", so can-utils can read and canplayer replay it.
class CandumpLogger final : public CanTransport {
 public:
  // Appends to `path`; `time_offset` is added to the clock (e.g. the Unix time at start).
  static Result<std::unique_ptr<CandumpLogger>> open(std::unique_ptr<CanTransport> inner,
                                                     const std::filesystem::path& path,
                                                     const Clock& clock, double time_offset = 0);
  ~CandumpLogger() override;

  Status send(const Frame& frame) override;
  Result<std::optional<Frame>> receive(double timeout_s) override;
  std::string name() const override { return inner_->name(); }
  CanTransport& inner() { return *inner_; }

 private:
  CandumpLogger(std::unique_ptr<CanTransport> inner, std::FILE* file, const Clock& clock,
                double offset)
      : inner_(std::move(inner)), file_(file), clock_(clock), offset_(offset) {}
  void write(const Frame& frame);

  std::unique_ptr<CanTransport> inner_;
  std::FILE* file_;
  const Clock& clock_;
  double offset_;
  std::mutex mutex_;
};

// One line of a candump -l log.
struct CandumpLine {
  double time = 0;
  std::string interface;
  Frame frame{};
};
Result<CandumpLine> parse_candump_line(const std::string& line);

}  // namespace sortcell::canopen
