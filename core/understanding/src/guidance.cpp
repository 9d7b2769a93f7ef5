// The guidance base: dialogue generating functions in English and Chinese.
#include "sortcell/understanding/guidance.hpp"

#include <algorithm>
#include <array>
#include <map>

namespace sortcell::understanding {

namespace {

bool zh(const Lexicon& lexicon) { return lexicon.language() == "zh"; }

bool is_container(const SceneObject& o) { return o.category == "container"; }

std::string name_word(const std::string& name, const Lexicon& lexicon) {
  if (name.empty() || name == "unknown") return zh(lexicon) ? "未知物体" : "unknown object";
  for (const auto& e : lexicon.entries()) {
    const bool noun = e.word_class == WordClass::Object || e.word_class == WordClass::Category ||
                      e.word_class == WordClass::Container;
    if (noun && e.value == name) return e.surface;
  }
  return name;
}

std::string article(const std::string& word) {
  return !word.empty() && std::string_view("aeiou").find(word.front()) != std::string_view::npos
             ? "an"
             : "a";
}

// The location words of a slot, from the speaker's side.
std::string location_word(const std::string& location, const Lexicon& lexicon, Viewpoint vp) {
  return lexicon.word_for(WordClass::Location, swap_side(location, vp));
}

// "to the left", "at the back", "in front"
std::string location_phrase_en(const std::string& location) {
  if (location == "back") return "at the back";
  if (location == "front") return "in front";
  return "to the " + location;
}

std::vector<std::string> ordered_locations(std::vector<std::string> locations) {
  static const std::array<std::string, 4> kOrder{"left", "right", "back", "front"};
  auto rank = [](const std::string& l) {
    return std::find(kOrder.begin(), kOrder.end(), l) - kOrder.begin();
  };
  std::stable_sort(locations.begin(), locations.end(),
                   [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  locations.erase(std::unique(locations.begin(), locations.end()), locations.end());
  return locations;
}

// Containers of one kind: "two baskets to the left and right", "左边和右边的两个篮子".
std::string container_phrase(const std::string& name, int count, std::vector<std::string> locations,
                             const Lexicon& lexicon, Viewpoint vp) {
  std::vector<std::string> spoken;
  for (auto& l : locations) spoken.push_back(swap_side(l, vp));
  spoken = ordered_locations(spoken);
  std::erase(spoken, std::string());
  const std::string word = name_word(name, lexicon);
  if (zh(lexicon)) {
    std::vector<std::string> words;
    for (const auto& l : spoken) words.push_back(lexicon.word_for(WordClass::Location, l));
    const std::string where = words.empty() ? "" : join_list(words, "zh") + "的";
    return where + number_words(count, "zh") + "个" + word;
  }
  std::string out = count == 1 ? article(word) + " " + word
                               : number_words(count, "en") + " " + lexicon.plural(word);
  if (spoken.empty()) return out;
  const bool sides = std::all_of(spoken.begin(), spoken.end(),
                                 [](const std::string& l) { return l == "left" || l == "right"; });
  if (sides) return out + " to the " + join_list(spoken, "en");
  std::vector<std::string> phrases;
  for (const auto& l : spoken) phrases.push_back(location_phrase_en(l));
  return out + " " + join_list(phrases, "en");
}

struct ContainerGroup {
  std::string name;
  int count = 0;
  std::vector<std::string> locations;
};

std::vector<ContainerGroup> group_containers(const SemanticMap& map) {
  std::vector<ContainerGroup> groups;
  for (const auto& o : map.objects) {
    if (!is_container(o)) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const ContainerGroup& g) { return g.name == o.name; });
    if (it == groups.end()) it = groups.insert(groups.end(), ContainerGroup{o.name, 0, {}});
    ++it->count;
    it->locations.push_back(o.location);
  }
  return groups;
}

std::vector<std::string> object_items(const std::vector<ObjectGroup>& groups,
                                      const Lexicon& lexicon) {
  std::vector<std::string> items;
  for (const auto& g : groups) items.push_back(group_phrase(g, lexicon));
  return items;
}

std::vector<std::string> container_items(const SemanticMap& map, const Lexicon& lexicon,
                                         Viewpoint vp) {
  std::vector<std::string> items;
  for (const auto& g : group_containers(map))
    items.push_back(container_phrase(g.name, g.count, g.locations, lexicon, vp));
  return items;
}

std::vector<SceneObject> objects_with_ids(const SemanticMap& map, const std::vector<int>& ids) {
  std::vector<SceneObject> out;
  for (const auto& o : map.objects)
    if (std::find(ids.begin(), ids.end(), o.id) != ids.end()) out.push_back(o);
  return out;
}

int total(const std::vector<ObjectGroup>& groups) {
  int n = 0;
  for (const auto& g : groups) n += g.count;
  return n;
}

// "Here are A, B, and C" / "这里有A、B，以及C"
std::string here_are(const std::vector<std::string>& objects,
                     const std::vector<std::string>& containers, int object_count,
                     const Lexicon& lexicon) {
  if (zh(lexicon)) {
    // "A、B，以及C": with containers to follow, 以及 is the list's one conjunction.
    std::string objects_text;
    for (std::size_t i = 0; i < objects.size(); ++i)
      objects_text += (i == 0 ? "" : "、") + objects[i];
    if (containers.empty()) return "这里有" + join_list(objects, "zh");
    return "这里有" + objects_text + (objects.empty() ? "" : "，以及") +
           join_list(containers, "zh");
  }
  std::vector<std::string> all = objects;
  all.insert(all.end(), containers.begin(), containers.end());
  const bool single =
      all.size() == 1 && (objects.empty() ? containers.size() == 1 : object_count == 1);
  return std::string(single ? "Here is " : "Here are ") + join_list(all, "en");
}

std::string describe_objects(const SemanticMap& map, const Lexicon& lexicon) {
  const auto groups = group_objects(map.objects);
  return here_are(object_items(groups, lexicon), {}, total(groups), lexicon);
}

std::string sentence_end(const Lexicon& lexicon) { return zh(lexicon) ? "。" : "."; }

std::string please_give_rules(const Lexicon& lexicon) {
  return zh(lexicon) ? "，请给出规则。" : ", please give the rules.";
}

bool has_objects(const SemanticMap& map) {
  return std::any_of(map.objects.begin(), map.objects.end(),
                     [](const SceneObject& o) { return !is_container(o); });
}

std::string container_word_of(const SceneObject& c, const Lexicon& lexicon, Viewpoint vp) {
  DestinationSpec spec;
  if (!c.name.empty()) spec.name = c.name;
  if (!c.location.empty()) spec.location = c.location;
  return destination_phrase(spec, lexicon, vp);
}

// ----- the dialogue generating functions -----

std::string rules_wanted(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  if (!has_objects(*in.map)) {
    if (zh(lx)) return "桌上没有需要分拣的东西。";
    return "There is nothing on the table to sort.";
  }
  return describe_scene(*in.map, lx, in.viewpoint) + please_give_rules(lx);
}

std::string not_understood(const GuidanceInput& in) {
  return std::string(zh(*in.lexicon) ? "抱歉，我没有听懂。"
                                     : "Sorry, I did not understand that. ") +
         rules_wanted(in);
}

std::string destination_missing(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  const auto groups = group_objects(objects_with_ids(*in.map, in.object_ids));
  // A category covering several kinds (the paper's "Sort fruit."): describe the whole scene.
  if (groups.size() != 1) return rules_wanted(in);
  const std::string what = group_phrase(groups.front(), lx);
  const auto containers = container_items(*in.map, lx, in.viewpoint);
  if (zh(lx)) {
    std::string out = what + "应该放到哪里？";
    if (!containers.empty()) out += "这里有" + join_list(containers, "zh") + "。";
    return out;
  }
  std::string bare = what;  // "a red apple" -> "red apple"
  if (bare.rfind("a ", 0) == 0) bare = bare.substr(2);
  if (bare.rfind("an ", 0) == 0) bare = bare.substr(3);
  std::string out = "Where should the " + bare + " go?";
  if (!containers.empty()) {
    const bool single = containers.size() == 1 && group_containers(*in.map).front().count == 1;
    out += std::string(single ? " There is " : " There are ") + join_list(containers, "en") + ".";
  }
  return out;
}

std::string object_missing(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  const std::string where = destination_phrase(in.destination, lx, in.viewpoint);
  const std::string scene = has_objects(*in.map) ? describe_objects(*in.map, lx) : "";
  if (zh(lx)) {
    const bool container = in.destination.name.has_value();
    return "哪些东西应该放到" + where + (container ? "里" : "") + "？" +
           (scene.empty() ? "" : scene + "。");
  }
  const bool container = in.destination.name.has_value();
  return "Which objects should go " + std::string(container ? "into " : "to ") + where + "?" +
         (scene.empty() ? "" : " " + scene + ".");
}

std::string object_not_in_scene(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  ObjectSpec spec = in.object;
  spec.quantity.reset();
  std::string what = object_phrase(spec, lx);
  if (!has_objects(*in.map))
    return zh(lx) ? "这里没有" + what + "，桌上没有需要分拣的东西。"
                  : "There are no " + what + " here; there is nothing on the table to sort.";
  if (zh(lx))
    return "这里没有" + what + "。" + describe_scene(*in.map, lx, in.viewpoint) +
           please_give_rules(lx);
  return "There are no " + what + " here. " + describe_scene(*in.map, lx, in.viewpoint) +
         please_give_rules(lx);
}

std::string destination_not_in_cell(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  const auto containers = container_items(*in.map, lx, in.viewpoint);
  const std::string name =
      in.destination.name ? name_word(*in.destination.name, lx) : (zh(lx) ? "容器" : "container");
  std::string missing;
  if (zh(lx)) {
    missing = (in.destination.location
                   ? location_word(*in.destination.location, lx, in.viewpoint) + "没有"
                   : "这里没有") +
              name + "。";
    if (containers.empty()) return missing + "这里没有可以放东西的容器。";
    return missing + "这里有" + join_list(containers, "zh") + "，应该放到哪里？";
  }
  missing = "There is no " + name +
            (in.destination.location
                 ? " " + location_phrase_en(swap_side(*in.destination.location, in.viewpoint))
                 : std::string()) +
            ".";
  if (containers.empty()) return missing + " There is no container to put things in.";
  const bool single = containers.size() == 1 && group_containers(*in.map).front().count == 1;
  return missing + (single ? " There is " : " There are ") + join_list(containers, "en") +
         ", where should they go?";
}

std::string ambiguous_destination(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  const std::string name = in.destination.name ? *in.destination.name : "container";
  std::vector<std::string> locations;
  for (const auto& o : in.map->objects)
    if (is_container(o) && o.name == name && !o.location.empty())
      locations.push_back(swap_side(o.location, in.viewpoint));
  locations = ordered_locations(locations);
  std::vector<std::string> options;
  for (const auto& l : locations)
    options.push_back(zh(lx) ? lx.word_for(WordClass::Location, l) + "的"
                             : "the one " + location_phrase_en(l));
  if (zh(lx)) {
    std::string list;
    for (std::size_t i = 0; i < options.size(); ++i) list += (i == 0 ? "" : "还是") + options[i];
    return "您指的是哪个" + name_word(name, lx) + "：" + list + "？";
  }
  std::string list;
  for (std::size_t i = 0; i < options.size(); ++i)
    list += (i == 0 ? "" : (i + 1 == options.size() ? " or " : ", ")) + options[i];
  return "Which " + name_word(name, lx) + " do you mean: " + list + "?";
}

std::string accepted(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  const auto groups = group_objects(objects_with_ids(*in.map, in.object_ids));
  const auto items = object_items(groups, lx);
  const std::string where = container_word_of(in.container, lx, in.viewpoint);
  const bool container = !in.container.name.empty();
  if (zh(lx))
    return "好的，我会把" + join_list(items, "zh") + "放到" + where + (container ? "里" : "") +
           "。";
  return "All right, I will put " + join_list(items, "en") + (container ? " in " : " to ") + where +
         ".";
}

std::string uncovered(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  const auto groups = group_objects(objects_with_ids(*in.map, in.object_ids));
  const auto items = object_items(groups, lx);
  const auto containers = group_containers(*in.map);
  // "in which basket" when every container is one kind, else "where".
  const bool one_kind = containers.size() == 1;
  if (zh(lx)) {
    return "这里还有" + join_list(items, "zh") + "，应该放到" +
           (one_kind ? "哪个" + name_word(containers.front().name, lx) + "里？" : "哪里？");
  }
  const bool one = total(groups) == 1;
  std::string out =
      std::string(one ? "Here is still " : "Here are still ") + join_list(items, "en");
  if (one_kind)
    return out + ", in which " + name_word(containers.front().name, lx) + " should " +
           (one ? "it" : "they") + " be placed?";
  return out + ", where should " + (one ? "it" : "they") + " be placed?";
}

std::string completed(const GuidanceInput& in) {
  return zh(*in.lexicon) ? "分拣完成。" : "Sorting is completed.";
}

std::string nothing_on_table(const GuidanceInput& in) {
  return zh(*in.lexicon) ? "桌上没有需要分拣的东西。" : "There is nothing on the table to sort.";
}

std::string stopping(const GuidanceInput& in) {
  return zh(*in.lexicon) ? "好的，停止。" : "Stopping.";
}

std::string status(const GuidanceInput& in) {
  const Lexicon& lx = *in.lexicon;
  if (in.map->objects.empty()) return zh(lx) ? "我什么也没看到。" : "I see nothing.";
  return describe_scene(*in.map, lx, in.viewpoint) + sentence_end(lx);
}

}  // namespace

std::vector<ObjectGroup> group_objects(const std::vector<SceneObject>& objects) {
  std::vector<ObjectGroup> groups;
  for (const auto& o : objects) {
    if (is_container(o)) continue;
    const std::string name = o.category == "unknown" ? "unknown" : o.name;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const ObjectGroup& g) {
      return g.name == name && g.colour == o.colour && g.size == o.size_class;
    });
    if (it == groups.end())
      it = groups.insert(groups.end(), ObjectGroup{name, o.colour, o.size_class, 0});
    ++it->count;
  }
  return groups;
}

std::string number_words(int n, const std::string& language) {
  if (language == "zh") {
    static const std::array<const char*, 10> kDigits{"零", "一", "二", "三", "四",
                                                     "五", "六", "七", "八", "九"};
    if (n == 2) return "两";
    if (n < 0 || n > 99) return std::to_string(n);
    if (n < 10) return kDigits[static_cast<std::size_t>(n)];
    const int tens = n / 10, units = n % 10;
    return std::string(tens == 1 ? "" : kDigits[static_cast<std::size_t>(tens)]) + "十" +
           (units ? kDigits[static_cast<std::size_t>(units)] : "");
  }
  static const std::array<const char*, 21> kWords{
      "no",       "one",     "two",     "three",     "four",     "five",     "six",
      "seven",    "eight",   "nine",    "ten",       "eleven",   "twelve",   "thirteen",
      "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen", "twenty"};
  if (n >= 0 && n <= 20) return kWords[static_cast<std::size_t>(n)];
  return std::to_string(n);
}

std::string join_list(const std::vector<std::string>& items, const std::string& language) {
  std::string out;
  const bool chinese = language == "zh";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) {
      const bool last = i + 1 == items.size();
      if (chinese)
        out += last ? "和" : "、";
      else if (last)
        out += items.size() > 2 ? ", and " : " and ";
      else
        out += ", ";
    }
    out += items[i];
  }
  return out;
}

std::string group_phrase(const ObjectGroup& group, const Lexicon& lexicon) {
  std::string adjectives;
  const bool chinese = zh(lexicon);
  for (const auto& [c, v] :
       {std::pair{WordClass::Size, group.size}, std::pair{WordClass::Colour, group.colour}})
    if (!v.empty()) adjectives += lexicon.word_for(c, v) + (chinese ? "" : " ");
  const std::string word = name_word(group.name, lexicon);
  if (chinese) return number_words(group.count, "zh") + "个" + adjectives + word;
  const std::string noun = group.count == 1 ? word : lexicon.plural(word);
  const std::string head = adjectives + noun;
  if (group.count == 1) return article(head) + " " + head;
  return number_words(group.count, "en") + " " + head;
}

std::string object_phrase(const ObjectSpec& spec, const Lexicon& lexicon) {
  std::string adjectives;
  const bool chinese = zh(lexicon);
  if (spec.size) adjectives += lexicon.word_for(WordClass::Size, *spec.size) + (chinese ? "" : " ");
  if (spec.colour)
    adjectives += lexicon.word_for(WordClass::Colour, *spec.colour) + (chinese ? "" : " ");
  const std::string word =
      spec.name ? name_word(*spec.name, lexicon) : (chinese ? "东西" : "object");
  const int q = spec.quantity.value_or(0);
  if (chinese) {
    if (q == kQuantityAll) return "所有" + adjectives + word;
    if (q >= 1) return number_words(q, "zh") + "个" + adjectives + word;
    return adjectives + word;
  }
  if (q == 1) return "one " + adjectives + word;
  const std::string plural = adjectives + lexicon.plural(word);
  if (q == kQuantityAll) return "all " + plural;
  if (q >= 2) return number_words(q, "en") + " " + plural;
  return plural;
}

std::string destination_phrase(const DestinationSpec& spec, const Lexicon& lexicon, Viewpoint vp) {
  const bool chinese = zh(lexicon);
  const std::string location = spec.location ? swap_side(*spec.location, vp) : "";
  if (chinese) {
    const std::string where =
        location.empty() ? "" : lexicon.word_for(WordClass::Location, location);
    if (!spec.name) return where.empty() ? "那里" : where;
    return (where.empty() ? "" : where + "的") + name_word(*spec.name, lexicon);
  }
  if (!spec.name) return location.empty() ? "there" : "the " + location;
  const std::string word = name_word(*spec.name, lexicon);
  if (location.empty()) return "the " + word;
  if (location == "left" || location == "right") return "the " + location + " " + word;
  return "the " + word + " " + location_phrase_en(location);
}

std::string rule_phrase(const ObjectSpec& object, const DestinationSpec& destination,
                        const Lexicon& lexicon, Viewpoint vp) {
  const std::string what = object_phrase(object, lexicon);
  const std::string where = destination_phrase(destination, lexicon, vp);
  if (zh(lexicon)) return "把" + what + "放到" + where + (destination.name ? "里" : "");
  return "put " + what + (destination.name ? " in " : " to ") + where;
}

std::string describe_scene(const SemanticMap& map, const Lexicon& lexicon, Viewpoint viewpoint) {
  const auto groups = group_objects(map.objects);
  return here_are(object_items(groups, lexicon), container_items(map, lexicon, viewpoint),
                  total(groups), lexicon);
}

std::string guidance(const GuidanceInput& in) {
  if (!in.lexicon || !in.map) return {};
  switch (in.state) {
    case GuidanceState::RulesWanted:
      return rules_wanted(in);
    case GuidanceState::NotUnderstood:
      return not_understood(in);
    case GuidanceState::DestinationMissing:
      return destination_missing(in);
    case GuidanceState::ObjectMissing:
      return object_missing(in);
    case GuidanceState::ObjectNotInScene:
      return object_not_in_scene(in);
    case GuidanceState::DestinationNotInCell:
      return destination_not_in_cell(in);
    case GuidanceState::AmbiguousDestination:
      return ambiguous_destination(in);
    case GuidanceState::Accepted:
      return accepted(in);
    case GuidanceState::Uncovered:
      return uncovered(in);
    case GuidanceState::Completed:
      return completed(in);
    case GuidanceState::NothingOnTable:
      return nothing_on_table(in);
    case GuidanceState::Stopping:
      return stopping(in);
    case GuidanceState::Status:
      return status(in);
  }
  return {};
}

}  // namespace sortcell::understanding
