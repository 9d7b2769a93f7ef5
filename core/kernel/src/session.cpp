#include "sortcell/kernel/session.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>

#include "sortcell/joint_bus.hpp"
#include "sortcell/kernel/containers.hpp"
#include "sortcell/language_backend.hpp"
#include "sortcell/program/executor.hpp"
#include "sortcell/program/intention.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/world.hpp"
#include "sortcell/scene_source.hpp"
#include "sortcell/speech_io.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::kernel {

const char* to_string(SessionState state) {
  switch (state) {
    case SessionState::Greet:
      return "greet";
    case SessionState::Perceive:
      return "perceive";
    case SessionState::Listen:
      return "listen";
    case SessionState::Understand:
      return "understand";
    case SessionState::Match:
      return "match";
    case SessionState::Guide:
      return "guide";
    case SessionState::Program:
      return "program";
    case SessionState::Execute:
      return "execute";
    case SessionState::Done:
      return "done";
  }
  return "?";
}

std::string SessionReport::to_json() const {
  nlohmann::json j;
  j["transcript"] = nlohmann::json::array();
  for (const auto& t : transcript)
    j["transcript"].push_back({{"speaker", t.speaker}, {"text", t.text}});
  j["objects"] = nlohmann::json::array();
  for (const auto& o : objects) {
    auto nullable = [](const std::string& s) {
      return s.empty() ? nlohmann::json() : nlohmann::json(s);
    };
    j["objects"].push_back({{"name", o.name},
                            {"colour", nullable(o.colour)},
                            {"size", nullable(o.size)},
                            {"final", o.final_place}});
  }
  j["rules"] = nlohmann::json::array();
  for (const auto& r : rules_json) j["rules"].push_back(nlohmann::json::parse(r));
  j["picks"] = picks;
  j["faults"] = nlohmann::json::array();
  for (const auto& f : faults)
    j["faults"].push_back({{"joint", f.joint}, {"reason", f.reason}, {"time", f.time}});
  j["completed"] = completed;
  return j.dump(2);
}

namespace {

// The robot's own words, per language; `session.words.<lang>.<key>` in the config overrides them.
const std::map<std::string, std::map<std::string, std::string>> kWords = {
    {"en",
     {{"greeting", "Hi, I am {name}, what can I do for you?"},
      {"okay", "Okay."},
      {"completed", "Sorting is completed."},
      {"stopping", "Okay, I stop."},
      {"not_understood",
       "Sorry, I did not understand that. Please tell me what to sort and where to put it."},
      {"cannot_exclude",
       "I can only sort the objects you name, not leave some out. Please tell me which "
       "objects to sort and where to put them."},
      {"left_over", "I stop here. {scene}"},
      {"nothing_left", "There is nothing left on the table."},
      {"fault", "The arm stopped: {reason}"},
      {"missed", "I could not pick up the {object}; I leave it on the table."},
      {"unreachable", "I cannot do that: {reason}"},
      {"rules_none", "There are no rules yet."},
      {"forgot", "Okay, I forgot the rules."}}},
    {"zh",
     {{"greeting", "你好，我是{name}，有什么可以帮你？"},
      {"okay", "好的。"},
      {"completed", "分拣完成。"},
      {"stopping", "好的，我停下来。"},
      {"not_understood", "抱歉，我没有听懂。请告诉我要分拣什么，放到哪里。"},
      {"cannot_exclude",
       "我只能分拣你说出的东西，不能把某些东西排除在外。请告诉我要分拣哪些东西，放到哪里。"},
      {"left_over", "我先停在这里。{scene}"},
      {"nothing_left", "桌上已经没有东西了。"},
      {"fault", "机械臂停止了：{reason}"},
      {"missed", "我没能抓起{object}，把它留在桌上。"},
      {"unreachable", "我做不到：{reason}"},
      {"rules_none", "还没有规则。"},
      {"forgot", "好的，我忘记了这些规则。"}}},
};

std::string fill(std::string text, const std::string& key, const std::string& value) {
  const std::string token = "{" + key + "}";
  for (auto pos = text.find(token); pos != std::string::npos;
       pos = text.find(token, pos + value.size()))
    text.replace(pos, token.size(), value);
  return text;
}

// root[a][b]... or a null node; yaml-cpp throws when indexing a missing node.
YAML::Node section(const YAML::Node& root, std::initializer_list<std::string> path) {
  YAML::Node node;
  node.reset(root);
  for (const auto& key : path) {
    if (!node.IsMap() || !node[key]) return YAML::Node();
    node.reset(node[key]);
  }
  return node;
}

std::string place_word(const WorldObject& o) {
  return o.where == WorldObject::Where::Destination ? o.location : "table";
}

}  // namespace

struct Session::Impl {
  Cell& cell;
  SessionOptions options;
  SessionReport report;
  std::string language;
  std::optional<understanding::Understanding> understanding;
  std::shared_ptr<SpeechIO> speech;
  std::shared_ptr<RuleMatcher> matcher;
  std::shared_ptr<SceneSource> source;
  std::shared_ptr<Recogniser> recogniser;
  std::shared_ptr<LanguageBackend> backend;
  std::shared_ptr<JointBus> bus;
  program::IntentionOptions intention_options;
  program::Executor::Options execution;      // safe motion: the arm, the cell and cell.limits
  std::vector<Eigen::Vector3d> cannot_sort;  // where objects lie that were explained as such
  int round = 0;
  int failed_rounds = 0;                     // rounds in a row in which no pick succeeded
  std::deque<Utterance> heard_while_moving;  // turns for the next prompt
  bool stop_heard = false;

  Impl(Cell& c, SessionOptions o) : cell(c), options(std::move(o)) {
    language = options.language == "auto" ? cell.config().language : options.language;
  }

  std::string words(const std::string& key) const {
    const YAML::Node custom = section(cell.config().root, {"session", "words", language, key});
    if (custom && custom.IsScalar()) return custom.Scalar();
    const auto& table = kWords.count(language) ? kWords.at(language) : kWords.at("en");
    return fill(table.at(key), "name", cell.geometry().robot_name);
  }

  // A failure to speak is logged, not fatal: the words stay in the transcript.
  void say(const std::string& text) {
    report.transcript.push_back({"robot", text});
    if (auto s = speech->say(text, language); !s) spdlog::warn("{}", s.message());
  }

  template <class I>
  Status take(std::shared_ptr<I>& out, const std::string& role) {
    auto plugin = cell.get<I>(role);
    if (!plugin) return plugin.error();
    out = *plugin;
    return {};
  }

  Status start() {
    auto u = understanding::Understanding::load(understanding::default_lexicon_dir());
    if (!u) return u.error();
    understanding.emplace(std::move(*u));
    if (auto s = take(speech, "speech"); !s) return s;
    if (auto s = take(matcher, "rule_matcher"); !s) return s;
    if (options.fresh) {
      if (auto s = matcher->forget(std::nullopt); !s) return s;
    }
    if (auto s = take(source, "scene_source"); !s) return s;
    if (auto s = take(recogniser, "recogniser"); !s) return s;
    if (auto s = take(backend, "language"); !s) return s;
    if (auto s = take(bus, "joint_bus"); !s) return s;
    if (!cell.kinematics())
      return make_error("the cell has no arm (cell.arm in " + cell.config().file.string() + ")");
    auto opts =
        program::read_cell_intention_options(cell.config().root, cell.config().file.string());
    if (!opts) return opts.error();
    intention_options = *opts;
    auto limits = program::read_cell_limits(cell.config().root, cell.config().file.string());
    if (!limits) return limits.error();
    execution.arm = cell.kinematics(), execution.cell = &cell.geometry(),
    execution.limits = *limits;
    return bus->enable();
  }

  Result<SemanticMap> perceive() {
    auto frame = source->grab();
    if (!frame) return frame.error();
    auto found = recogniser->recognise(*frame);
    if (!found) return found.error();
    SemanticMap map;
    map.stamp = frame->stamp;
    map.objects = found->objects;
    for (std::size_t i = 0; i < map.objects.size(); ++i)
      map.objects[i].id = static_cast<int>(i) + 1;
    auto containers = cell_containers(cell);
    if (!containers) return containers.error();
    add_containers(map, *containers);
    auto vocabulary = vocabulary_of(map);
    if (auto s = speech->set_vocabulary(vocabulary); !s) spdlog::warn("{}", s.message());
    return map;
  }

  Vocabulary vocabulary_of(const SemanticMap& map) const {
    Vocabulary v;
    v.language = language;
    for (const auto& o : map.objects) {
      if (o.category == "container") {
        v.destinations.push_back(o.name);
        v.locations.push_back(o.location);
      } else if (o.name != "unknown") {
        v.scene_objects.push_back(o.name);
        if (!o.colour.empty()) v.scene_colours.push_back(o.colour);
      }
    }
    return v;
  }

  static const SceneObject* find_object(const SemanticMap& map, int id) {
    for (const auto& o : map.objects)
      if (o.id == id) return &o;
    return nullptr;
  }

  // An object already explained as one the arm cannot sort (ids change between
  // perceptions: known by where it lies, within 2 cm).
  bool known_unsortable(const SemanticMap& map, int id) const {
    const SceneObject* o = find_object(map, id);
    return o && std::any_of(cannot_sort.begin(), cannot_sort.end(), [&](const auto& p) {
             return (p - o->pose.translation()).norm() < 0.02;
           });
  }

  // Programs and runs one round for the covered objects. false: the round could not run.
  bool execute(const std::vector<Coverage>& coverage, const SemanticMap& map) {
    ++round;
    // A rule whose destination cannot be reached is explained and forgotten (it could
    // never run); an object that cannot be sorted is explained once and left on the table.
    auto runnable = program::runnable(coverage, map, cell.geometry(), *cell.kinematics(),
                                      intention_options, execution.limits);
    for (int id : runnable.left_out)
      if (const SceneObject* o = find_object(map, id)) cannot_sort.push_back(o->pose.translation());
    for (const auto& reason : runnable.reasons) say(fill(words("unreachable"), "reason", reason));
    for (int id : runnable.dropped_rules)
      if (auto s = matcher->forget(id); !s) spdlog::warn("{}", s.message());
    if (runnable.coverage.empty()) return false;
    auto intention = program::interpret(runnable.coverage, map, cell.geometry(), *cell.kinematics(),
                                        intention_options, execution.limits);
    if (!intention) return internal(intention.message());
    auto source_text = backend->emit(*intention);
    if (!source_text) return internal(source_text.message());
    const std::string file =
        (cell.state_dir() / ("round-" + std::to_string(round) + ".rl")).string();
    auto matrix = backend->compile(*source_text, file);
    if (!matrix) return internal(matrix.message());
    if (cell.faults().fire("session.before_execute")) std::raise(SIGKILL);

    int picks_before = report.picks;
    std::vector<std::string> missed;
    std::size_t task = 0;
    program::Executor executor(execution);
    auto status =
        executor.run(*matrix, *bus, cell.clock(), &cell.stop_flag(), [&](const MatrixRow& row) {
          listen_while_moving();
          if (row.check_code != kCheckHand) return;
          if (row.value > 0.5) {  // closed at an object: it must be held now
            auto state = bus->state();
            const bool held = state && state->holding;
            if (held) {
              ++report.picks;
            } else if (task < intention->tasks.size()) {
              missed.push_back(intention->tasks[task].label);
            }
            if (cell.faults().fire("session.after_grasp")) std::raise(SIGKILL);
          } else if (report.picks > picks_before || !missed.empty()) {
            ++task;  // opened over the destination: this object's pick-and-place is done
            if (cell.faults().fire("session.after_release")) std::raise(SIGKILL);
          }
        });
    if (!status && cell.stop_flag().load()) {  // asked to stop (said, typed or SIGINT), not a fault
      stop_heard = true;
      say(words("stopping"));
      return false;
    }
    if (!status) {
      if (auto state = bus->state(); state)
        for (const auto& f : state->faults) report.faults.push_back(f);
      if (report.faults.empty())
        report.faults.push_back({"", status.message(), cell.clock().now()});
      say(fill(words("fault"), "reason", status.message()));
      return false;
    }
    failed_rounds = report.picks > picks_before ? 0 : failed_rounds + 1;
    if (failed_rounds >= 2) {  // retried once after re-perceiving: report and stop trying
      for (const auto& m : missed) say(fill(words("missed"), "object", m));
      return false;
    }
    return true;
  }

  // Between rows of a motion: a stop is acted on at once, anything else said
  // is kept as the answer to the next prompt.
  void listen_while_moving() {
    auto heard = speech->poll();
    if (!heard || heard->status != Utterance::Status::Heard) return;
    if (analyse(heard->text).command.intent != Intent::Stop) {
      heard_while_moving.push_back(*heard);
      return;
    }
    report.transcript.push_back({"user", heard->text});
    cell.stop_flag().store(true);
  }

  // A user turn as a command, in the cell's viewpoint (whose left is left).
  understanding::Analysis analyse(const std::string& text) {
    const auto viewpoint = understanding::viewpoint_from_string(cell.geometry().viewpoint);
    return understanding->analyse(text, options.language, viewpoint);
  }

  Result<Utterance> next_turn() {
    if (heard_while_moving.empty()) return speech->listen();
    Utterance u = heard_while_moving.front();
    heard_while_moving.pop_front();
    return u;
  }

  bool internal(const std::string& message) {
    spdlog::error("{}", message);
    report.faults.push_back({"", message, cell.clock().now()});
    return false;
  }

  bool has_objects(const SemanticMap& map) const {
    return std::any_of(map.objects.begin(), map.objects.end(),
                       [](const SceneObject& o) { return o.category != "container"; });
  }

  Result<SessionReport> run() {
    if (auto s = start(); !s) return s.error();
    say(words("greeting"));
    bool executed_last = false;
    for (int turn = 0; turn < options.max_turns; ++turn) {
      auto map = perceive();
      if (!map) return map.error();
      if (!has_objects(*map)) {
        report.completed = report.picks > 0;
        say(words(report.completed ? "completed" : "nothing_left"));
        break;
      }
      // Automatic operation: rules already in the rule base sort what they cover.
      auto all = matcher->match_all(*map, language);
      if (!all) return all.error();
      for (auto& c : all->coverage)  // explained already: no rule's to sort any more
        std::erase_if(c.object_ids, [&](int id) { return known_unsortable(*map, id); });
      const bool covers = std::any_of(all->coverage.begin(), all->coverage.end(),
                                      [](const Coverage& c) { return !c.object_ids.empty(); });
      if (covers) {
        executed_last = execute(all->coverage, *map);
        if (executed_last) continue;
        if (stop_heard || !report.faults.empty()) break;
      }
      if (all->state == MatchResult::State::Uncovered && executed_last) {
        say(all->guidance);  // "Here are still two green apples, in which basket ...?"
      }
      executed_last = false;

      auto heard = next_turn();
      if (!heard) return heard.error();
      if (heard->status == Utterance::Status::Closed) {
        auto scene = matcher->describe(*map, language);
        say(fill(words("left_over"), "scene", scene ? *scene : ""));
        break;
      }
      if (heard->status != Utterance::Status::Heard) {
        say(words("not_understood"));
        continue;
      }
      report.transcript.push_back({"user", heard->text});
      // "apples on the left and pears on the right": each command in turn.
      const auto analysis = analyse(heard->text);
      bool going = true;
      for (const Command& command : understanding::commands(analysis)) {
        if (options.language == "auto") language = command.language;
        if (!(going = respond(command, *map, !analysis.negation.empty()))) break;
      }
      if (!going) break;
    }
    return finish();
  }

  // Answers one command; false ends the session. `excluding`: the text said which objects
  // not to sort, which no rule can hold.
  bool respond(const Command& command, const SemanticMap& map, bool excluding) {
    switch (command.intent) {
      case Intent::Stop:
        say(words("stopping"));
        return false;
      case Intent::Status: {
        auto scene = matcher->describe(map, language);
        say(scene ? *scene : scene.message());
        return true;
      }
      case Intent::ListRules: {
        auto rules = matcher->rules();
        if (!rules || rules->empty()) {
          say(words("rules_none"));
          return true;
        }
        std::string text;
        for (const auto& r : *rules)
          text += (text.empty() ? "" : " ") + std::to_string(r.id) + ": " + r.text;
        say(text);
        return true;
      }
      case Intent::ForgetRules:
        if (auto s = matcher->forget(command.rule_index); !s)
          say(s.message());
        else
          say(words("forgot"));
        return true;
      case Intent::Unknown:
        say(words(excluding ? "cannot_exclude" : "not_understood"));
        return true;
      case Intent::Sort:
        break;
    }
    auto result = matcher->submit(command, map);
    if (!result) {
      say(result.message());
      return true;
    }
    if (result->state == MatchResult::State::Valid) {
      say(words("okay"));
      if (cell.faults().fire("session.after_rule")) std::raise(SIGKILL);
    } else {
      say(result->guidance);
    }
    return true;
  }

  SessionReport finish() {
    if (World* world = cell.world()) {
      for (const auto& o : world->objects())
        report.objects.push_back({o.name, o.colour, o.size_class, place_word(o)});
    }
    if (auto rules = matcher ? matcher->rules() : Result<std::vector<Rule>>(make_error(""));
        rules) {
      for (const auto& r : *rules) report.rules_json.push_back(understanding::rule_to_json(r));
    }
    return report;
  }
};

Session::Session(Cell& cell, SessionOptions options)
    : impl_(std::make_unique<Impl>(cell, std::move(options))) {}
Session::~Session() = default;

Result<SessionReport> Session::run() { return impl_->run(); }

Status Session::reset_world(Cell& cell, const std::filesystem::path& spec_path) {
  auto* world = dynamic_cast<scene::SimWorld*>(cell.world());
  if (!world) return make_error("the cell has no simulated world to reset");
  auto spec = scene::read_world_spec(spec_path);
  if (!spec) return spec.error();
  auto objects = render::place_objects(*spec, cell.geometry(), spec->seed.value_or(1));
  if (!objects) return objects.error();
  auto destinations = scene::place_destinations(*spec, cell.geometry());
  if (!destinations) return destinations.error();
  return world->reset(std::move(*objects), std::move(*destinations));
}

Result<std::unique_ptr<Cell>> open_session_cell(const SessionSetup& setup) {
  auto config = load_cell_config(setup.config);
  if (!config) return config.error();
  CellOptions options;
  options.state_dir = setup.state_dir;
  if (!setup.script.empty()) {
    YAML::Node speech;
    speech["script"] = std::filesystem::absolute(setup.script).string();
    options.param_overrides["speech"] = speech;
  }
  const std::filesystem::path world = setup.world.empty() ? config->world : setup.world;
  auto cell = Cell::open(std::move(*config), options);
  if (!cell) return cell.error();
  if (auto* sim = dynamic_cast<scene::SimWorld*>((*cell)->world()); sim && !world.empty()) {
    const bool reset = !setup.world.empty() || setup.fresh || sim->empty();
    if (auto s = reset ? Session::reset_world(**cell, world) : sim->restore_held(); !s)
      return s.error();
  }
  return cell;
}

}  // namespace sortcell::kernel
