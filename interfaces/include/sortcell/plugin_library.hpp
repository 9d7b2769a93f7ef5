// Opening one plugin library by path and creating instances from it. The
// kernel's loader adds the search path, trust rules and configuration on top;
// the conformance suites use this directly so third parties test the real .so.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "sortcell/plugin.hpp"
#include "sortcell/result.hpp"

namespace sortcell {

struct PluginInfo {
  std::string name, version, description, interface_id;
  std::uint32_t interface_version = 0;
  std::filesystem::path path;
  ParamSpecs parameters;
};

class PluginLibrary {
 public:
  // Opens with RTLD_NOW | RTLD_LOCAL and checks every descriptor field before
  // any plugin function runs. Errors name the file and what was expected.
  static Result<std::shared_ptr<PluginLibrary>> open(const std::filesystem::path& path);

  const PluginInfo& info() const { return info_; }

  // A new instance of the interface I; it keeps the library loaded for as
  // long as it lives and is destroyed (after shutdown()) by the plugin's own destroy.
  template <class I>
  Result<std::shared_ptr<I>> create() const {
    auto plugin = create_checked(I::kInterfaceId, I::kInterfaceVersion);
    if (!plugin) return plugin.error();
    auto typed = std::dynamic_pointer_cast<I>(std::move(*plugin));
    if (!typed) return make_error(info_.path.string() + ": the object it created is not a " + I::kInterfaceId);
    return typed;
  }

  // Without a static type (the kernel checks the interface id itself).
  Result<std::shared_ptr<Plugin>> create_checked(const std::string& interface_id,
                                                 std::uint32_t interface_version) const;

  struct Handle;  // the open library (Boost.DLL), private to the implementation

 private:
  std::shared_ptr<Handle> handle_;
  const PluginDescriptor* descriptor_ = nullptr;
  PluginInfo info_;
};

}  // namespace sortcell
