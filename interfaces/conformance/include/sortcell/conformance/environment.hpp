// What a contract test hands a plugin: a simulated clock, temporary state and
// cache folders, the default cell geometry, and a logger whose lines it counts.
#pragma once

#include <doctest/doctest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "sortcell/conformance/temp_dir.hpp"
#include "sortcell/plugin.hpp"
#include "sortcell/plugin_library.hpp"

namespace sortcell::conformance {

class TestEnvironment {
 public:
  explicit TestEnvironment(const std::string& instance = "under_test") {
    std::filesystem::create_directories(dir_.path / "state");
    std::filesystem::create_directories(dir_.path / "cache");
    sink_ = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text_);
    logger_ = std::make_shared<spdlog::logger>(instance, sink_);
    logger_->set_level(spdlog::level::trace);
    cell_.slots = {{"left", {0.35, 0.65, 0.0}}, {"right", {0.35, -0.65, 0.0}}};
    context_.instance_name = instance;
    context_.logger = logger_;
    context_.clock = &clock_;
    context_.cell = &cell_;
    context_.stop_requested = &stop_;
    context_.state_dir = dir_.path / "state";
    context_.cache_dir = dir_.path / "cache";
  }
  TestEnvironment(const TestEnvironment&) = delete;
  TestEnvironment& operator=(const TestEnvironment&) = delete;

  Context& context() { return context_; }
  SimulatedClock& clock() { return clock_; }
  CellGeometry& cell() { return cell_; }
  const std::filesystem::path& root() const { return dir_.path; }
  std::string log_text() const { return log_text_.str(); }

 private:
  TempDir dir_{"sortcell-contract"};
  std::ostringstream log_text_;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> logger_;
  SimulatedClock clock_;
  CellGeometry cell_;
  std::atomic<bool> stop_{false};
  Context context_;
};

// Opens the plugin library at `path`; fails the test with the loader's message.
inline std::shared_ptr<PluginLibrary> open_library(const std::string& path) {
  auto lib = PluginLibrary::open(path);
  REQUIRE_MESSAGE(lib.ok(), (lib.ok() ? std::string() : lib.message()));
  return *lib;
}

// Validates `yaml` against the plugin's declaration (as the kernel does).
inline ParamCheck check_params(const PluginLibrary& lib, const std::string& yaml,
                               const std::filesystem::path& base_dir = {}) {
  return validate_params(YAML::Load(yaml.empty() ? "{}" : yaml), lib.info().parameters,
                         "<contract>", lib.info().name, base_dir);
}

// A configured instance of interface I, or a failed test.
template <class I>
std::shared_ptr<I> configured(const PluginLibrary& lib, TestEnvironment& env,
                              const std::string& yaml = "{}",
                              const std::filesystem::path& base_dir = {}) {
  auto created = lib.create<I>();
  REQUIRE_MESSAGE(created.ok(), (created.ok() ? std::string() : created.message()));
  auto params = check_params(lib, yaml, base_dir);
  REQUIRE_MESSAGE(params.ok(), (params.ok() ? std::string() : to_error(params.problems).message));
  auto status = (*created)->configure(env.context(), params.params);
  REQUIRE_MESSAGE(status.ok(), (status.ok() ? std::string() : status.message()));
  return *created;
}

}  // namespace sortcell::conformance
