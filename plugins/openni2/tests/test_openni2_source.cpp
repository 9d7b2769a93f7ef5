// Without a sensor (every machine here) the source must refuse to configure with a clear
// message; with one, it must deliver a frame. The generic contract runs on the descriptor.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "sortcell/conformance/environment.hpp"
#include "sortcell/scene_source.hpp"

using namespace sortcell;
using namespace sortcell::conformance;

TEST_CASE("openni2: configures with a device, or says clearly that there is none") {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  CHECK(lib->info().name == "openni2");
  CHECK(lib->info().interface_id == std::string(SceneSource::kInterfaceId));
  TestEnvironment env;
  auto params = check_params(*lib, "{timeout: 1.0}");
  REQUIRE(params.ok());
  auto created = lib->create<SceneSource>();
  REQUIRE(created.ok());
  auto source = *created;
  Status status;
  CHECK_NOTHROW(status = source->configure(env.context(), params.params));
  if (status.ok()) {
    MESSAGE("a sensor is connected: grabbing one frame");
    auto frame = source->grab();
    CHECK_MESSAGE(frame.ok(), (frame.ok() ? "" : frame.message()));
  } else {
    MESSAGE(status.message());
    CHECK(status.message().find("openni2: cannot open the RGB-D sensor") == 0);
    CHECK(status.message().find("pcd") != std::string::npos);  // says what to use instead
    CHECK_FALSE(source->grab().ok());                           // refused, not crashed
  }
  CHECK_NOTHROW(source->shutdown());
  CHECK_NOTHROW(source->shutdown());
  CHECK_FALSE(check_params(*lib, "{timeout: 0}").ok());
}
