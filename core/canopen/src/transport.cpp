#include "sortcell/canopen/transport.hpp"

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

namespace sortcell::canopen {

CanTransport::~CanTransport() = default;

namespace {

std::string errno_text(int err) { return std::strerror(err); }

// Reads one frame if one is waiting. 16 bytes or an error that says what came.
Result<std::optional<Frame>> read_frame(int fd, const std::string& name) {
  Frame frame;
  std::memset(&frame, 0, sizeof frame);
  const ssize_t n = ::read(fd, &frame, sizeof frame);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::optional<Frame>{};
    return make_error(name + ": reading a CAN frame failed: " + errno_text(errno));
  }
  if (n == 0) return make_error(name + ": the other end of the bus closed");
  if (static_cast<std::size_t>(n) != sizeof frame)
    return make_error(name + ": received " + std::to_string(n) + " bytes; a CAN frame has " +
                      std::to_string(sizeof frame));
  if (frame.can_dlc > CAN_MAX_DLEN)
    return make_error(name + ": received a frame with length " + std::to_string(frame.can_dlc) +
                      "; classic CAN carries at most 8 bytes");
  return std::optional<Frame>{frame};
}

Status write_frame(int fd, const Frame& frame, const std::string& name) {
  const ssize_t n = ::write(fd, &frame, sizeof frame);
  if (n == static_cast<ssize_t>(sizeof frame)) return {};
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN))
    return make_error(name + ": transmit queue full (bus off or no other node acknowledging?)");
  if (n < 0) return make_error(name + ": sending " + to_candump(frame) + " failed: " + errno_text(errno));
  return make_error(name + ": sent only " + std::to_string(n) + " of 16 bytes");
}

class SocketCanTransport final : public CanTransport {
 public:
  SocketCanTransport(int fd, std::string interface) : fd_(fd), name_(std::move(interface)) {}
  ~SocketCanTransport() override { ::close(fd_); }
  Status send(const Frame& frame) override { return write_frame(fd_, frame, name_); }
  Result<std::optional<Frame>> receive(double timeout_s) override {
    pollfd p{fd_, POLLIN, 0};
    const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno != EINTR) return make_error(name_ + ": poll failed: " + errno_text(errno));
    if (r <= 0) return std::optional<Frame>{};
    return read_frame(fd_, name_);
  }
  std::string name() const override { return name_; }

 private:
  int fd_;
  std::string name_;
};

}  // namespace

Result<std::unique_ptr<CanTransport>> open_socketcan(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    return make_error("CAN interface name '" + interface + "' is empty or too long");
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT)
      return make_error("cannot open CAN interface '" + interface +
                        "': this machine's kernel has no SocketCAN (socket(PF_CAN): " +
                        errno_text(err) +
                        "); load it with 'modprobe can_raw' (and 'modprobe vcan' for a virtual "
                        "bus), or use 'transport: socketpair' to run against simulated drives");
    return make_error("cannot open a CAN socket for '" + interface + "': " + errno_text(err));
  }
  ifreq ifr;
  std::memset(&ifr, 0, sizeof ifr);
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    ::close(fd);
    return make_error("CAN interface '" + interface + "' not found (" + errno_text(err) +
                      "); bring it up with 'ip link set " + interface +
                      " up type can bitrate 500000' or create a virtual one with 'ip link add dev " +
                      interface + " type vcan'");
  }
  // Error frames (bus off, error passive, lost arbitration ...) arrive as frames with CAN_ERR_FLAG.
  can_err_mask_t err_mask = CAN_ERR_MASK;
  ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  sockaddr_can addr;
  std::memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    const int err = errno;
    ::close(fd);
    return make_error("cannot bind to CAN interface '" + interface + "': " + errno_text(err));
  }
  return std::unique_ptr<CanTransport>(new SocketCanTransport(fd, interface));
}

// ----- socketpair -----

SocketPairEnd::SocketPairEnd(int fd, Clock& clock, std::string name)
    : fd_(fd), clock_(clock), name_(std::move(name)) {}

SocketPairEnd::~SocketPairEnd() { ::close(fd_); }

Status SocketPairEnd::send(const Frame& frame) { return write_frame(fd_, frame, name_); }

Result<std::optional<Frame>> SocketPairEnd::poll() { return read_frame(fd_, name_); }

Result<std::optional<Frame>> SocketPairEnd::receive(double timeout_s) {
  const double deadline = clock_.now() + std::max(0.0, timeout_s);
  for (;;) {
    auto got = poll();
    if (!got || got->has_value()) return got;
    const double remaining = deadline - clock_.now();
    if (remaining <= 0) return std::optional<Frame>{};
    if (idle_) {
      idle_(remaining);
    } else if (clock_.simulated()) {
      clock_.sleep_for(std::min(remaining, 0.001));
    } else {
      pollfd p{fd_, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(std::ceil(remaining * 1000.0)));
    }
  }
}

Result<SocketPair> make_socketpair(Clock& clock) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) < 0)
    return make_error(std::string("socketpair failed: ") + errno_text(errno));
  SocketPair pair;
  pair.a = std::make_unique<SocketPairEnd>(fds[0], clock, "socketpair");
  pair.b = std::make_unique<SocketPairEnd>(fds[1], clock, "socketpair");
  return pair;
}

// ----- candump log -----

Result<std::unique_ptr<CandumpLogger>> CandumpLogger::open(std::unique_ptr<CanTransport> inner,
                                                           const std::filesystem::path& path,
                                                           const Clock& clock, double offset) {
  std::FILE* file = std::fopen(path.c_str(), "a");
  if (!file)
    return make_error(path.string() + ": cannot open the candump log for writing: " +
                      errno_text(errno));
  return std::unique_ptr<CandumpLogger>(new CandumpLogger(std::move(inner), file, clock, offset));
}

CandumpLogger::~CandumpLogger() { std::fclose(file_); }

void CandumpLogger::write(const Frame& frame) {
  std::lock_guard lock(mutex_);
  std::fprintf(file_, "(%.6f) %s %s\n", clock_.now() + offset_, inner_->name().c_str(),
               to_candump(frame).c_str());
  std::fflush(file_);
}

Status CandumpLogger::send(const Frame& frame) {
  Status s = inner_->send(frame);
  if (s) write(frame);
  return s;
}

Result<std::optional<Frame>> CandumpLogger::receive(double timeout_s) {
  auto got = inner_->receive(timeout_s);
  if (got && got->has_value()) write(**got);
  return got;
}

Result<CandumpLine> parse_candump_line(const std::string& line) {
  std::istringstream in(line);
  std::string stamp, iface, frame;
  if (!(in >> stamp >> iface >> frame) || stamp.size() < 3 || stamp.front() != '(' ||
      stamp.back() != ')')
    return make_error("'" + line + "': expected a candump -l line '(seconds) iface ID#DATA'");
  CandumpLine out;
  try {
    out.time = std::stod(stamp.substr(1, stamp.size() - 2));
  } catch (...) {
    return make_error("'" + line + "': the time stamp is not a number");
  }
  auto parsed = parse_candump(frame);
  if (!parsed) return parsed.error();
  out.interface = iface;
  out.frame = *parsed;
  return out;
}

}  // namespace sortcell::canopen
