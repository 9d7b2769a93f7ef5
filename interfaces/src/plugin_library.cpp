#include "sortcell/plugin_library.hpp"

#include <boost/dll/shared_library.hpp>
#include <dlfcn.h>

#include <cstdio>

namespace sortcell {

struct PluginLibrary::Handle {
  boost::dll::shared_library library;
};

namespace {
std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}
}  // namespace

Result<std::shared_ptr<PluginLibrary>> PluginLibrary::open(const std::filesystem::path& path) {
  const std::string where = path.string();
  auto handle = std::make_shared<Handle>();
  boost::dll::fs::error_code ec;
  handle->library.load(boost::dll::fs::path(where),
                       boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, ec);
  if (ec || !handle->library.is_loaded()) {
    const char* why = dlerror();  // Boost.DLL keeps dlopen's own message out of ec
    return make_error(where + ": cannot load plugin library: " +
                      (why ? std::string(why) : ec.message()));
  }
  // Never unmapped: data a plugin returned (a cloud's shared_ptr control block,
  // a vtable) may outlive every handle, and dlclose would pull its code away.
  ::dlopen(handle->library.location().c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  if (!handle->library.has(kDescriptorSymbol))
    return make_error(where + ": not a sortcell plugin (no '" + kDescriptorSymbol +
                      "' symbol; write SORTCELL_PLUGIN(...) in one source file)");
  const auto& d = handle->library.get<const PluginDescriptor>(kDescriptorSymbol);
  if (d.magic != kPluginMagic)
    return make_error(where + ": not a sortcell plugin (descriptor magic " + hex(d.magic) +
                      ", expected " + hex(kPluginMagic) + ")");
  if (d.abi_version != kPluginAbiVersion)
    return make_error(where + ": plugin ABI version " + std::to_string(d.abi_version) +
                      ", this sortcell expects " + std::to_string(kPluginAbiVersion) +
                      " (rebuild the plugin against this sortcell)");
  if (d.descriptor_size != sizeof(PluginDescriptor))
    return make_error(where + ": plugin descriptor is " + std::to_string(d.descriptor_size) +
                      " bytes, expected " + std::to_string(sizeof(PluginDescriptor)));
  if (!d.interface_id || !d.name || !d.version || !d.create || !d.destroy || !d.parameters)
    return make_error(where + ": plugin descriptor has an empty field");

  auto lib = std::shared_ptr<PluginLibrary>(new PluginLibrary());
  lib->handle_ = std::move(handle);
  lib->descriptor_ = &d;
  lib->info_.name = d.name;
  lib->info_.version = d.version;
  lib->info_.description = d.description ? d.description : "";
  lib->info_.interface_id = d.interface_id;
  lib->info_.interface_version = d.interface_version;
  lib->info_.path = std::filesystem::absolute(path).lexically_normal();
  try {
    lib->info_.parameters = d.parameters();
  } catch (const std::exception& e) {
    return make_error(where + ": plugin '" + lib->info_.name +
                      "' failed to declare its parameters: " + e.what());
  }
  return lib;
}

Result<std::shared_ptr<Plugin>> PluginLibrary::create_checked(
    const std::string& interface_id, std::uint32_t interface_version) const {
  const std::string who = info_.path.string() + ": plugin '" + info_.name + "'";
  if (info_.interface_id != interface_id)
    return make_error(who + " implements " + info_.interface_id + ", expected " + interface_id);
  if (info_.interface_version != interface_version)
    return make_error(who + " implements " + interface_id + " version " +
                      std::to_string(info_.interface_version) + ", expected version " +
                      std::to_string(interface_version));
  Plugin* raw = nullptr;
  try {
    raw = descriptor_->create();
  } catch (const std::exception& e) {
    return make_error(who + ": create failed: " + e.what());
  }
  if (!raw) return make_error(who + ": create returned nothing");
  // The deleter holds the library, so its code outlives the object.
  auto keep = handle_;
  auto destroy = descriptor_->destroy;
  return std::shared_ptr<Plugin>(raw, [keep, destroy](Plugin* p) {
    p->shutdown();
    destroy(p);
  });
}

}  // namespace sortcell
