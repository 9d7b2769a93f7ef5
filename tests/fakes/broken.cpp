// Deliberately broken plugin libraries that prove the loader's messages.
// BROKEN_KIND selects the defect: abi, magic, size, empty (a null create).
#include "fake.hpp"
#include "sortcell/scene_source.hpp"

namespace {
class Dummy final : public sortcell::SceneSource {
 public:
  static sortcell::ParamSpecs parameters() { return {}; }

 protected:
  sortcell::Status on_configure(const sortcell::Context&, const sortcell::Params&) override {
    return {};
  }
  sortcell::Result<sortcell::Frame> do_grab() override { return sortcell::make_error("dummy"); }
};
}  // namespace

#if defined(BROKEN_NO_SYMBOL)
extern "C" __attribute__((visibility("default"))) int not_a_descriptor;
int not_a_descriptor = 1;
#else
SORTCELL_PLUGIN_EXPORT const ::sortcell::PluginDescriptor sortcell_plugin_descriptor{
    BROKEN_MAGIC,
    BROKEN_ABI,
    BROKEN_SIZE,
    sortcell::SceneSource::kInterfaceId,
    sortcell::SceneSource::kInterfaceVersion,
    BROKEN_NAME,
    "0.0.1",
    "deliberately broken",
    &Dummy::parameters,
    []() -> sortcell::Plugin* { return new Dummy(); },
    [](sortcell::Plugin* p) noexcept { delete p; }};
#endif
