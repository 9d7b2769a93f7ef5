// The generic plugin contract, for every interface. Use it from one test file:
//
//   struct Traits {
//     using Interface = sortcell::Recogniser;
//     static std::string library() { return SORTCELL_TEST_PLUGIN; }
//     static std::string valid_params() { return "{voxel: 0.005}"; }            // YAML
//     static std::vector<std::string> invalid_params() { return {"{voxel: -1}"}; }
//     // One domain call; true when it succeeded. Used to check call order.
//     static bool exercise(sortcell::Recogniser& r, sortcell::conformance::TestEnvironment& env);
//     // Optional: static void prepare(TestEnvironment& env) sets up services before configure.
//   };
//   TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, Traits);
#pragma once

#include <type_traits>
#include <vector>

#include "sortcell/conformance/environment.hpp"

namespace sortcell::conformance {

template <class T, class = void>
struct has_prepare : std::false_type {};
template <class T>
struct has_prepare<T, std::void_t<decltype(T::prepare(std::declval<TestEnvironment&>()))>>
    : std::true_type {};

template <class Traits>
void prepare(TestEnvironment& env) {
  if constexpr (has_prepare<Traits>::value) Traits::prepare(env);
}

}  // namespace sortcell::conformance

TEST_CASE_TEMPLATE_DEFINE("plugin contract", Traits, sortcell_plugin_contract) {
  using namespace sortcell;
  using namespace sortcell::conformance;
  using I = typename Traits::Interface;
  auto lib = open_library(Traits::library());
  const PluginInfo& info = lib->info();

  SUBCASE("the descriptor names the interface, and every parameter is declared fully") {
    CHECK(info.interface_id == std::string(I::kInterfaceId));
    CHECK(info.interface_version == I::kInterfaceVersion);
    CHECK_FALSE(info.name.empty());
    CHECK_FALSE(info.version.empty());
    CHECK_FALSE(info.description.empty());
    for (const auto& p : info.parameters) {
      INFO("parameter " << p.name);
      CHECK_FALSE(p.name.empty());
      CHECK_FALSE(p.description.empty());
      if (p.default_value && (p.min || p.max)) {
        if (const auto* d = std::get_if<double>(&*p.default_value)) {
          CHECK((!p.min || *d >= *p.min));
          CHECK((!p.max || *d <= *p.max));
        }
      }
    }
  }

  SUBCASE("valid parameters configure; the domain call then works") {
    TestEnvironment env;
    prepare<Traits>(env);
    auto plugin = configured<I>(*lib, env, Traits::valid_params());
    CHECK(plugin->lifecycle() == Lifecycle::Configured);
    CHECK(Traits::exercise(*plugin, env));
  }

  SUBCASE("invalid parameters are refused, by validation or by configure, without exceptions") {
    for (const auto& yaml : Traits::invalid_params()) {
      INFO("params: " << yaml);
      TestEnvironment env;
      prepare<Traits>(env);
      auto params = check_params(*lib, yaml);
      if (!params.ok()) {
        CHECK_FALSE(to_error(params.problems).message.empty());
        continue;
      }
      auto plugin = lib->template create<I>();
      REQUIRE(plugin.ok());
      Status status;
      CHECK_NOTHROW(status = (*plugin)->configure(env.context(), params.params));
      CHECK_FALSE(status.ok());
      if (!status.ok()) CHECK_FALSE(status.message().empty());
    }
  }

  SUBCASE("unknown parameters are refused with their name") {
    auto params = check_params(*lib, "{no_such_parameter_xyz: 1}");
    REQUIRE_FALSE(params.ok());
    CHECK(to_error(params.problems).message.find("no_such_parameter_xyz") != std::string::npos);
  }

  SUBCASE("calls out of order are refused; shutdown is idempotent") {
    TestEnvironment env;
    prepare<Traits>(env);
    auto created = lib->template create<I>();
    REQUIRE(created.ok());
    auto plugin = *created;
    CHECK_FALSE(Traits::exercise(*plugin, env));  // before configure
    auto params = check_params(*lib, Traits::valid_params());
    REQUIRE(params.ok());
    REQUIRE(plugin->configure(env.context(), params.params).ok());
    CHECK_FALSE(plugin->configure(env.context(), params.params).ok());  // twice
    plugin->shutdown();
    CHECK_NOTHROW(plugin->shutdown());
    CHECK(plugin->lifecycle() == Lifecycle::ShutDown);
    CHECK_FALSE(Traits::exercise(*plugin, env));  // after shutdown
    CHECK_FALSE(plugin->configure(env.context(), params.params).ok());
  }

  SUBCASE("the plugin logs through the logger it was given, not the global one") {
    std::ostringstream global_text;
    auto global = std::make_shared<spdlog::logger>(
        "contract-global", std::make_shared<spdlog::sinks::ostream_sink_mt>(global_text));
    global->set_level(spdlog::level::trace);
    auto previous = spdlog::default_logger();
    spdlog::set_default_logger(global);
    {
      TestEnvironment env;
      prepare<Traits>(env);
      auto plugin = configured<I>(*lib, env, Traits::valid_params());
      Traits::exercise(*plugin, env);
      plugin->shutdown();
    }
    spdlog::set_default_logger(previous);
    CHECK_MESSAGE(global_text.str().empty(), "logged to the global logger: " << global_text.str());
  }
}
