#pragma once

#include <string>
#include <vector>

#include "sortcell/plugin.hpp"

namespace sortcell {

struct Utterance {
  enum class Status {
    Heard,     // text holds what was said
    Silence,   // nothing was said before the timeout
    Rejected,  // something was said, but not a command the cell understands
    Closed,    // the input has ended (end of script or stdin)
  };
  Status status = Status::Silence;
  std::string text;
  double confidence = 0.0;  // 0..1
  std::string language;     // en | zh, when known
};
const char* to_string(Utterance::Status status);

// What the cell can currently talk about, so a recogniser can prefer it.
struct Vocabulary {
  std::string language = "en";
  std::vector<std::string> scene_objects;  // canonical names on the table now
  std::vector<std::string> scene_colours;
  std::vector<std::string> destinations;  // containers in the cell
  std::vector<std::string> locations;     // slot words the cell has
};

class SpeechIO : public Plugin {
 public:
  static constexpr const char* kInterfaceId = "sortcell.SpeechIO";
  static constexpr std::uint32_t kInterfaceVersion = 2;  // 2: poll()
  ~SpeechIO() override;

  Result<Utterance> listen() {
    return guarded("listen", [&] { return do_listen(); });
  }
  // What was said since the last call, without waiting (Silence when nothing).
  // The session asks while the arm moves, so that a "stop" is heard then.
  Result<Utterance> poll() {
    return guarded("poll", [&] { return do_poll(); });
  }
  Status say(const std::string& text, const std::string& language) {
    return guarded("say", [&] { return do_say(text, language); });
  }
  Status set_vocabulary(const Vocabulary& vocabulary) {
    return guarded("set_vocabulary", [&] { return do_set_vocabulary(vocabulary); });
  }

 protected:
  virtual Result<Utterance> do_listen() = 0;
  virtual Status do_say(const std::string& text, const std::string& language) = 0;
  virtual Status do_set_vocabulary(const Vocabulary&) { return {}; }
  // A source that cannot be asked without blocking hears nothing during motion.
  virtual Result<Utterance> do_poll() { return Utterance{}; }
};

}  // namespace sortcell
