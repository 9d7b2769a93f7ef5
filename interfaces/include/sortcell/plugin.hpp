// The base of every plugin, its lifecycle, and the descriptor a plugin library exports.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>

#include <spdlog/logger.h>

#include "sortcell/clock.hpp"
#include "sortcell/params.hpp"
#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell {

// Fault injection points that tests arm (kernel: "session.after_pick", plugins:
// "recognise" ...). fire() is true once the point has been reached `count` times.
class FaultInjector {
 public:
  virtual ~FaultInjector();
  virtual bool fire(const std::string& point) = 0;
};

// What the kernel hands a plugin at configure().
struct Context {
  std::string instance_name;                 // e.g. "recogniser"
  std::shared_ptr<spdlog::logger> logger;    // child logger named after the instance
  Clock* clock = nullptr;                    // never null after the kernel built the context
  const CellGeometry* cell = nullptr;        // the cell's geometry
  Kinematics* kinematics = nullptr;          // when the cell has an arm
  World* world = nullptr;                    // when the cell is simulated
  FaultInjector* faults = nullptr;           // optional
  const std::atomic<bool>* stop_requested = nullptr;
  std::filesystem::path state_dir;           // persistent state (rule base, world)
  std::filesystem::path cache_dir;           // caches ($XDG_CACHE_HOME/sortcell)

  bool stopping() const { return stop_requested && stop_requested->load(); }
};

enum class Lifecycle { Created, Configured, ShutDown };

// A small non-copyable base. configure() and shutdown() are the kernel's
// lifecycle; derived interfaces expose domain calls that are refused out of
// order and that turn any escaped exception into an Error naming the plugin.
class Plugin {
 public:
  Plugin() = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  virtual ~Plugin();

  Status configure(const Context& context, const Params& params);
  void shutdown() noexcept;  // idempotent
  Lifecycle lifecycle() const { return lifecycle_; }
  const std::string& instance_name() const { return context_.instance_name; }

 protected:
  virtual Status on_configure(const Context& context, const Params& params) = 0;
  virtual void on_shutdown() noexcept {}

  const Context& context() const { return context_; }
  spdlog::logger& log() const;

  // Runs a domain call: refused unless configured, exceptions become Errors.
  template <class F>
  auto guarded(const char* call, F&& body) -> decltype(body()) {
    using R = decltype(body());
    if (lifecycle_ != Lifecycle::Configured) return R(make_error(refusal(call)));
    try {
      return body();
    } catch (const std::exception& e) {
      return R(make_error(escaped(call, e.what())));
    } catch (...) {
      return R(make_error(escaped(call, "unknown exception")));
    }
  }

 private:
  std::string refusal(const char* call) const;
  std::string escaped(const char* call, const char* what) const;

  Context context_;
  Lifecycle lifecycle_ = Lifecycle::Created;
};

// ----- the descriptor every plugin library exports -----

inline constexpr std::uint32_t kPluginMagic = 0x5343504cu;  // "SCPL"
inline constexpr std::uint32_t kPluginAbiVersion = 1;
inline constexpr const char* kDescriptorSymbol = "sortcell_plugin_descriptor";

struct PluginDescriptor {
  std::uint32_t magic;
  std::uint32_t abi_version;
  std::uint32_t descriptor_size;
  const char* interface_id;
  std::uint32_t interface_version;
  const char* name;
  const char* version;
  const char* description;
  ParamSpecs (*parameters)();
  Plugin* (*create)();
  void (*destroy)(Plugin*) noexcept;
};

}  // namespace sortcell

#define SORTCELL_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Writes the descriptor of a plugin library. Class must derive from Interface and
// have a static `ParamSpecs parameters()`.
#define SORTCELL_PLUGIN(Class, Interface, Name, Version, Description)                   \
  static_assert(std::is_base_of_v<Interface, Class>, #Class " must derive from " #Interface); \
  SORTCELL_PLUGIN_EXPORT const ::sortcell::PluginDescriptor sortcell_plugin_descriptor{ \
      ::sortcell::kPluginMagic,                                                         \
      ::sortcell::kPluginAbiVersion,                                                    \
      sizeof(::sortcell::PluginDescriptor),                                             \
      Interface::kInterfaceId,                                                          \
      Interface::kInterfaceVersion,                                                     \
      Name,                                                                             \
      Version,                                                                          \
      Description,                                                                      \
      &Class::parameters,                                                               \
      []() -> ::sortcell::Plugin* { return new Class(); },                              \
      [](::sortcell::Plugin* p) noexcept { delete p; }}
