// The rule-base file reader of the topic-tree plugin. A rule base it accepts
// must survive being stored again: written and read back, it holds the same
// rules (a rule is never lost by a save). The user's words are kept exactly
// when they are UTF-8; YAML cannot hold other bytes, so the writer replaces them.
#pragma once

#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "rule_store.hpp"

namespace sortcell::fuzz {

inline int fuzz_one_rule_base(const std::uint8_t* data, std::size_t size) {
  const auto path = write_input(data, size, "rules.yaml");
  auto rules = topic_tree::read_rules(path);
  if (!rules) {
    require(rules.message().rfind(path.string(), 0) == 0, "an error names the file",
            rules.message());
    return 0;
  }
  const auto stored = scratch_dir() / "rules-stored.yaml";
  const Status written = topic_tree::write_rules(stored, *rules);
  require(written.ok(), "an accepted rule base can be stored",
          written.ok() ? "" : written.message());
  auto again = topic_tree::read_rules(stored);
  const std::string text = topic_tree::rules_to_yaml(*rules);
  require(again.ok(), "a stored rule base reads back", again.ok() ? text : again.message());
  require(again->size() == rules->size(), "the round trip keeps every rule", text);
  for (std::size_t i = 0; i < rules->size(); ++i) {
    const Rule& a = (*rules)[i];
    const Rule& b = (*again)[i];
    require(a.text == b.text || !is_utf8(a.text), "the round trip keeps the user's words", text);
    require(a.id == b.id && a.object.name == b.object.name && a.object.colour == b.object.colour &&
                a.object.size == b.object.size && a.object.quantity == b.object.quantity &&
                a.destination.name == b.destination.name &&
                a.destination.location == b.destination.location,
            "the round trip keeps each rule as it was", text);
  }
  return 0;
}

}  // namespace sortcell::fuzz
