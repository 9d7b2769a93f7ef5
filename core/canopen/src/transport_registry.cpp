#include "sortcell/canopen/transport_registry.hpp"

#include <map>
#include <mutex>

namespace sortcell::canopen {
namespace {
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::unique_ptr<CanTransport>>& registry() {
  static std::map<std::string, std::unique_ptr<CanTransport>> r;
  return r;
}
}  // namespace

void provide_transport(const std::string& name, std::unique_ptr<CanTransport> transport) {
  std::lock_guard lock(registry_mutex());
  registry()[name] = std::move(transport);
}

Result<std::unique_ptr<CanTransport>> take_transport(const std::string& name) {
  std::lock_guard lock(registry_mutex());
  auto it = registry().find(name);
  if (it == registry().end() || !it->second)
    return make_error("no injected CAN transport named '" + name +
                      "' (provide_transport() must be called before configure)");
  auto t = std::move(it->second);
  registry().erase(it);
  return t;
}

}  // namespace sortcell::canopen
