// sortcell-drive-sim: simulated CiA 402 drives on a real CAN interface, so the
// socketcan bus can be tried on vcan0 without hardware:
//
//   sudo modprobe vcan && sudo ip link add dev vcan0 type vcan && sudo ip link set vcan0 up
//   sortcell-drive-sim --interface vcan0 --nodes 1,2,3,4,5,6,7 &
//   candump vcan0        # watch the bus
//
// then run a cell whose joint_bus is {plugin: socketcan, params: {interface: vcan0, ...}}.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "sortcell/canopen/simulated_drive.hpp"

namespace {
volatile std::sig_atomic_t running = 1;
void on_signal(int) { running = 0; }

int usage(const char* why) {
  std::fprintf(stderr,
               "sortcell-drive-sim: %s\n"
               "usage: sortcell-drive-sim [--interface IFACE] [--nodes N,N,...] [--step SECONDS]\n",
               why);
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  std::string iface = "vcan0";
  std::vector<int> nodes = {1, 2, 3, 4, 5, 6, 7};
  double step = 0.001;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage("simulated CiA 402 drives on a CAN interface"), 0;
    if (i + 1 >= argc) return usage(("missing value after " + arg).c_str());
    const std::string value = argv[++i];
    if (arg == "--interface") {
      iface = value;
    } else if (arg == "--nodes") {
      nodes.clear();
      std::stringstream in(value);
      for (std::string n; std::getline(in, n, ',');) {
        char* end = nullptr;
        const long id = std::strtol(n.c_str(), &end, 10);
        if (n.empty() || *end || id < 1 || id > 127) return usage(("bad node id '" + n + "' (1..127)").c_str());
        nodes.push_back(static_cast<int>(id));
      }
    } else if (arg == "--step") {
      step = std::atof(value.c_str());
      if (!(step > 0 && step <= 0.1)) return usage("--step is a time step in seconds, 0 < step <= 0.1");
    } else {
      return usage(("unknown option " + arg).c_str());
    }
  }
  auto transport = sortcell::canopen::open_socketcan(iface);
  if (!transport) {
    std::fprintf(stderr, "sortcell-drive-sim: error: %s\n", transport.message().c_str());
    return 1;
  }
  auto clock = sortcell::make_real_clock();
  sortcell::canopen::SimulatedNetwork network(std::move(*transport), *clock, step);
  for (int n : nodes) network.add_drive(static_cast<std::uint8_t>(n));
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "sortcell-drive-sim: %zu drives on %s; Ctrl-C stops\n", nodes.size(), iface.c_str());
  while (running) network.run_for(step);
  return 0;
}
