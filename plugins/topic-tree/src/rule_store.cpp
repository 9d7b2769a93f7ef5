#include "rule_store.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <set>

namespace sortcell::topic_tree {

namespace {

Error at(const std::filesystem::path& file, const YAML::Node& node, const std::string& message) {
  const auto mark = node.Mark();
  return make_error(Diagnostic{file.string(), mark.line >= 0 ? mark.line + 1 : 0,
                               mark.column >= 0 ? mark.column + 1 : 0, message}
                        .format());
}

const std::set<std::string> kSizes{"big", "small"};
const std::set<std::string> kLocations{"left", "right", "back", "front"};

// An optional string field: absent or null -> nullopt.
Status optional_field(const std::filesystem::path& file, const YAML::Node& map, const char* key,
                      std::optional<std::string>& out,
                      const std::set<std::string>* allowed = nullptr) {
  const YAML::Node node = map[key];
  if (!node || node.IsNull()) return {};
  if (!node.IsScalar() || node.Scalar().empty())
    return at(file, node, std::string("'") + key + "' must be a word or null");
  if (allowed && !allowed->count(node.Scalar())) {
    std::string list;
    for (const auto& a : *allowed) list += (list.empty() ? "" : ", ") + a;
    return at(
        file, node,
        std::string("'") + key + "' must be one of " + list + ", not '" + node.Scalar() + "'");
  }
  out = node.Scalar();
  return {};
}

Status check_keys(const std::filesystem::path& file, const YAML::Node& map,
                  const std::set<std::string>& keys) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (!keys.count(key)) {
      std::string list;
      for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
      return at(file, kv.first, "unknown key '" + key + "' (expected " + list + ")");
    }
  }
  return {};
}

Result<Rule> read_rule(const std::filesystem::path& file, const YAML::Node& node) {
  if (!node.IsMap()) return at(file, node, "a rule must be a map with id, object and destination");
  if (auto s = check_keys(file, node, {"id", "text", "language", "object", "destination"}); !s)
    return s.error();
  Rule rule;
  const YAML::Node id = node["id"];
  try {
    if (!id) return at(file, node, "the rule has no 'id'");
    rule.id = id.as<int>();
  } catch (const YAML::Exception&) {
    return at(file, id, "'id' must be an integer");
  }
  if (rule.id < 1) return at(file, id, "'id' must be 1 or more");
  if (node["text"] && node["text"].IsScalar()) rule.text = node["text"].Scalar();
  if (node["language"] && node["language"].IsScalar()) rule.language = node["language"].Scalar();
  const YAML::Node object = node["object"];
  if (!object || !object.IsMap()) return at(file, node, "the rule has no 'object' map");
  if (auto s = check_keys(file, object, {"name", "colour", "size", "quantity"}); !s)
    return s.error();
  if (auto s = optional_field(file, object, "name", rule.object.name); !s) return s.error();
  if (auto s = optional_field(file, object, "colour", rule.object.colour); !s) return s.error();
  if (auto s = optional_field(file, object, "size", rule.object.size, &kSizes); !s)
    return s.error();
  const YAML::Node quantity = object["quantity"];
  if (quantity && !quantity.IsNull()) {
    if (quantity.IsScalar() && quantity.Scalar() == "all") {
      rule.object.quantity = kQuantityAll;
    } else {
      try {
        rule.object.quantity = quantity.as<int>();
      } catch (const YAML::Exception&) {
        return at(file, quantity, "'quantity' must be 'all', an integer or null");
      }
      if (*rule.object.quantity < 1) return at(file, quantity, "'quantity' must be 1 or more");
    }
  }
  const YAML::Node destination = node["destination"];
  if (!destination || !destination.IsMap())
    return at(file, node, "the rule has no 'destination' map");
  if (auto s = check_keys(file, destination, {"name", "location"}); !s) return s.error();
  if (auto s = optional_field(file, destination, "name", rule.destination.name); !s)
    return s.error();
  if (auto s =
          optional_field(file, destination, "location", rule.destination.location, &kLocations);
      !s)
    return s.error();
  if (!rule.object.name && !rule.object.colour && !rule.object.size)
    return at(file, object, "the rule's object names nothing (give name, colour or size)");
  if (!rule.destination.location && !rule.destination.name)
    return at(file, destination, "the rule's destination names nothing (give location or name)");
  return rule;
}

void emit_optional(YAML::Emitter& out, const char* key, const std::optional<std::string>& value) {
  out << YAML::Key << key << YAML::Value;
  if (value)
    out << *value;
  else
    out << YAML::Null;
}

}  // namespace

Result<std::vector<Rule>> read_rules(const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    return make_error(Diagnostic{file.string(), 0, 0, "cannot read the rule base"}.format());
  } catch (const YAML::ParserException& e) {
    return make_error(
        Diagnostic{file.string(), e.mark.line + 1, e.mark.column + 1, e.msg}.format());
  }
  if (!root.IsMap())
    return make_error(
        Diagnostic{file.string(), 1, 1, "expected a map with 'version' and 'rules'"}.format());
  if (auto s = check_keys(file, root, {"version", "rules"}); !s) return s.error();
  const YAML::Node version = root["version"];
  if (!version) return make_error(Diagnostic{file.string(), 1, 1, "missing 'version'"}.format());
  if (!version.IsScalar() || version.Scalar() != std::to_string(kRuleFileVersion))
    return at(file, version,
              "unsupported rule base version '" +
                  (version.IsScalar() ? version.Scalar() : std::string("?")) +
                  "' (this sortcell reads version " + std::to_string(kRuleFileVersion) + ")");
  std::vector<Rule> rules;
  const YAML::Node list = root["rules"];
  if (!list || list.IsNull()) return rules;
  if (!list.IsSequence()) return at(file, list, "'rules' must be a list");
  std::set<int> ids;
  for (const auto& node : list) {
    auto rule = read_rule(file, node);
    if (!rule) return rule.error();
    if (!ids.insert(rule->id).second)
      return at(file, node["id"], "rule id " + std::to_string(rule->id) + " appears twice");
    rules.push_back(std::move(*rule));
  }
  return rules;
}

std::string rules_to_yaml(const std::vector<Rule>& rules) {
  YAML::Emitter out;
  out << YAML::Comment(
      "sortcell rule base: the sorting rules users gave (topic tree: object -> destination)");
  out << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << kRuleFileVersion;
  out << YAML::Key << "rules" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : rules) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << r.id;
    out << YAML::Key << "text" << YAML::Value << YAML::DoubleQuoted << r.text;
    out << YAML::Key << "language" << YAML::Value << (r.language.empty() ? "en" : r.language);
    out << YAML::Key << "object" << YAML::Value << YAML::Flow << YAML::BeginMap;
    emit_optional(out, "name", r.object.name);
    emit_optional(out, "colour", r.object.colour);
    emit_optional(out, "size", r.object.size);
    out << YAML::Key << "quantity" << YAML::Value;
    if (!r.object.quantity)
      out << YAML::Null;
    else if (*r.object.quantity == kQuantityAll)
      out << "all";
    else
      out << *r.object.quantity;
    out << YAML::EndMap;
    out << YAML::Key << "destination" << YAML::Value << YAML::Flow << YAML::BeginMap;
    emit_optional(out, "name", r.destination.name);
    emit_optional(out, "location", r.destination.location);
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Status write_rules(const std::filesystem::path& file, const std::vector<Rule>& rules) {
  const std::string text = rules_to_yaml(rules);
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path temp = file.string() + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return make_error(temp.string() + ": error: cannot write: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(temp.c_str());
      return make_error(temp.string() + ": error: cannot write: " + reason);
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced || ::rename(temp.c_str(), file.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    return make_error(file.string() + ": error: cannot replace the rule base: " + reason);
  }
  return {};
}

bool from_newer_version(const std::filesystem::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && root["version"] && root["version"].as<int>() > kRuleFileVersion;
  } catch (const YAML::Exception&) {
    return false;
  }
}

Result<std::filesystem::path> set_aside(const std::filesystem::path& file) {
  for (int n = 1; n < 10000; ++n) {
    const std::filesystem::path target = file.string() + ".corrupt-" + std::to_string(n);
    if (std::filesystem::exists(target)) continue;
    std::error_code ec;
    std::filesystem::rename(file, target, ec);
    if (ec)
      return make_error(file.string() +
                        ": error: cannot move the corrupt rule base aside: " + ec.message());
    return target;
  }
  return make_error(file.string() + ": error: too many corrupt rule bases set aside already");
}

}  // namespace sortcell::topic_tree
