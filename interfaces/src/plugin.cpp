#include "sortcell/plugin.hpp"

#include <spdlog/spdlog.h>

#include "sortcell/joint_bus.hpp"
#include "sortcell/language_backend.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/scene_source.hpp"
#include "sortcell/speech_io.hpp"

namespace sortcell {

// Out-of-line destructors: type information has one home, this library.
Plugin::~Plugin() = default;
SceneSource::~SceneSource() = default;
Recogniser::~Recogniser() = default;
SpeechIO::~SpeechIO() = default;
RuleMatcher::~RuleMatcher() = default;
LanguageBackend::~LanguageBackend() = default;
JointBus::~JointBus() = default;
Kinematics::~Kinematics() = default;
World::~World() = default;
FaultInjector::~FaultInjector() = default;

Status Plugin::configure(const Context& context, const Params& params) {
  const std::string name = context.instance_name.empty() ? "plugin" : context.instance_name;
  if (lifecycle_ == Lifecycle::Configured)
    return make_error("plugin '" + name + "': configure() called twice");
  if (lifecycle_ == Lifecycle::ShutDown)
    return make_error("plugin '" + name + "': configure() called after shutdown()");
  if (!context.logger || !context.clock)
    return make_error("plugin '" + name + "': configure() needs a logger and a clock");
  context_ = context;
  Status status = [&]() -> Status {
    try {
      return on_configure(context_, params);
    } catch (const std::exception& e) {
      return make_error(escaped("configure", e.what()));
    } catch (...) {
      return make_error(escaped("configure", "unknown exception"));
    }
  }();
  if (status) lifecycle_ = Lifecycle::Configured;
  return status;
}

void Plugin::shutdown() noexcept {
  if (lifecycle_ == Lifecycle::ShutDown) return;
  if (lifecycle_ == Lifecycle::Configured) {
    try {
      on_shutdown();
    } catch (...) {  // on_shutdown is noexcept; belt and braces for the kernel
    }
  }
  lifecycle_ = Lifecycle::ShutDown;
}

spdlog::logger& Plugin::log() const {
  return context_.logger ? *context_.logger : *spdlog::default_logger();
}

std::string Plugin::refusal(const char* call) const {
  const std::string name = context_.instance_name.empty() ? "plugin" : context_.instance_name;
  const char* why = lifecycle_ == Lifecycle::Created ? "before configure()" : "after shutdown()";
  return "plugin '" + name + "': " + call + "() called " + why;
}

std::string Plugin::escaped(const char* call, const char* what) const {
  const std::string name = context_.instance_name.empty() ? "plugin" : context_.instance_name;
  return "plugin '" + name + "': " + call + "() failed with an exception: " + what;
}

const char* to_string(Utterance::Status status) {
  switch (status) {
    case Utterance::Status::Heard: return "heard";
    case Utterance::Status::Silence: return "silence";
    case Utterance::Status::Rejected: return "rejected";
    case Utterance::Status::Closed: return "closed";
  }
  return "?";
}

const char* to_string(Intent intent) {
  switch (intent) {
    case Intent::Sort: return "sort";
    case Intent::Stop: return "stop";
    case Intent::Status: return "status";
    case Intent::Unknown: return "unknown";
    case Intent::ListRules: return "list_rules";
    case Intent::ForgetRules: return "forget_rules";
  }
  return "?";
}

const char* to_string(MatchResult::State state) {
  switch (state) {
    case MatchResult::State::Valid: return "valid";
    case MatchResult::State::Incomplete: return "incomplete";
    case MatchResult::State::ObjectNotInScene: return "object_not_in_scene";
    case MatchResult::State::DestinationNotInCell: return "destination_not_in_cell";
    case MatchResult::State::NothingLeft: return "nothing_left";
    case MatchResult::State::AllCovered: return "all_covered";
    case MatchResult::State::Uncovered: return "uncovered";
    case MatchResult::State::NotACommand: return "not_a_command";
  }
  return "?";
}

}  // namespace sortcell
