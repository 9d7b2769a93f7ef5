// The `sortcell parse` JSON object (DESIGN.md, "sortcell parse details").
#include <nlohmann/json.hpp>

#include "sortcell/understanding/understanding.hpp"

namespace sortcell::understanding {

namespace {

using nlohmann::json;

json optional_string(const std::optional<std::string>& value) {
  return value ? json(*value) : json(nullptr);
}

json quantity_json(const std::optional<int>& quantity) {
  if (!quantity) return nullptr;
  if (*quantity == kQuantityAll) return "all";
  if (*quantity == 1) return "one";
  return *quantity;
}

json command_object(const Command& c) {
  json j;
  j["intent"] = to_string(c.intent);
  j["object"] = {{"name", optional_string(c.object.name)},
                 {"colour", optional_string(c.object.colour)},
                 {"size", optional_string(c.object.size)},
                 {"quantity", quantity_json(c.object.quantity)}};
  j["destination"] = {{"name", optional_string(c.destination.name)},
                      {"location", optional_string(c.destination.location)}};
  j["complete"] = c.complete;
  j["language"] = c.language;
  if (c.intent == Intent::ForgetRules)
    j["rule_index"] = c.rule_index ? json(*c.rule_index) : json(nullptr);
  return j;
}

json tree_json(const SyntaxNode& node) {
  json j{{"kind", node.kind}, {"word", node.word}, {"value", node.value}};
  if (!node.role.empty()) j["role"] = node.role;
  if (!node.children.empty()) {
    j["children"] = json::array();
    for (const auto& child : node.children) j["children"].push_back(tree_json(child));
  }
  return j;
}

// Invalid UTF-8 is replaced, never thrown about: parse prints JSON for any input.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

std::string command_to_json(const Command& command) { return dump(command_object(command)); }

std::string rule_to_json(const Rule& rule) {
  Command c;
  c.intent = Intent::Sort;
  c.object = rule.object;
  c.destination = rule.destination;
  c.complete = rule.object.name.has_value() && rule.destination.location.has_value();
  c.language = rule.language;
  c.text = rule.text;
  return command_to_json(c);
}

std::string analysis_to_json(const Analysis& analysis, bool with_tree) {
  json j = command_object(analysis.command);
  j["dropped"] = analysis.dropped;
  j["unknown"] = analysis.unknown;
  j["corrected"] = analysis.corrected;
  j["notes"] = analysis.notes;
  j["then"] = json::array();
  for (const Command& c : analysis.then) j["then"].push_back(command_object(c));
  if (with_tree) j["tree"] = tree_json(analysis.tree);
  return dump(j);
}

}  // namespace sortcell::understanding
