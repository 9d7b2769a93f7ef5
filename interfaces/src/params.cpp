#include "sortcell/params.hpp"

#include <cmath>
#include <set>
#include <sstream>

namespace sortcell {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::DoubleList: return "list of numbers";
    case ParamType::StringList: return "list of strings";
    case ParamType::Node: return "yaml";
  }
  return "?";
}

namespace {
ParamSpec spec(std::string name, ParamType type, std::optional<ParamValue> def,
               std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.default_value = std::move(def);
  s.description = std::move(description);
  return s;
}
}  // namespace

ParamSpec param_bool(std::string name, bool def, std::string description) {
  return spec(std::move(name), ParamType::Bool, def, std::move(description));
}
ParamSpec param_int(std::string name, std::int64_t def, std::int64_t min, std::int64_t max,
                    std::string description) {
  auto s = spec(std::move(name), ParamType::Int, def, std::move(description));
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  return s;
}
ParamSpec param_double(std::string name, double def, double min, double max,
                       std::string description) {
  auto s = spec(std::move(name), ParamType::Double, def, std::move(description));
  s.min = min;
  s.max = max;
  return s;
}
ParamSpec param_string(std::string name, std::string def, std::string description,
                       std::vector<std::string> choices) {
  auto s = spec(std::move(name), ParamType::String, std::move(def), std::move(description));
  s.choices = std::move(choices);
  return s;
}
ParamSpec param_path(std::string name, std::optional<std::string> def, std::string description) {
  // No default: optional, given as "" (wrap in required() to demand it).
  return spec(std::move(name), ParamType::Path, ParamValue(def.value_or("")), std::move(description));
}
ParamSpec param_doubles(std::string name, std::vector<double> def, std::string description) {
  return spec(std::move(name), ParamType::DoubleList, std::move(def), std::move(description));
}
ParamSpec param_strings(std::string name, std::vector<std::string> def, std::string description) {
  return spec(std::move(name), ParamType::StringList, std::move(def), std::move(description));
}
ParamSpec param_node(std::string name, std::string description) {
  // Node parameters are optional: an absent node is a Null node.
  auto s = spec(std::move(name), ParamType::Node, std::nullopt, std::move(description));
  return s;
}
ParamSpec required(ParamSpec s) {
  s.default_value.reset();
  return s;
}

std::filesystem::path Params::get_path(const std::string& name) const {
  std::filesystem::path p = get_string(name);
  if (p.empty() || p.is_absolute() || base_dir_.empty()) return p;
  return (base_dir_ / p).lexically_normal();
}

YAML::Node Params::get_node(const std::string& name) const {
  auto it = nodes_.find(name);
  return it == nodes_.end() ? YAML::Node() : it->second;
}

std::string format_value(const ParamValue& value) {
  std::ostringstream out;
  std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>) {
          out << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<V, std::string>) {
          out << '"' << v << '"';
        } else if constexpr (std::is_same_v<V, std::vector<double>> ||
                             std::is_same_v<V, std::vector<std::string>>) {
          out << '[';
          for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
          out << ']';
        } else {
          out << v;
        }
      },
      value);
  return out.str();
}

namespace {

Diagnostic at(const YAML::Node& node, const std::string& file, std::string message) {
  const YAML::Mark mark = node.Mark();
  return {file, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1,
          std::move(message)};
}

template <class T>
std::optional<T> scalar_as(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::optional<double> number(const YAML::Node& node) {
  auto d = scalar_as<double>(node);
  if (d && !std::isfinite(*d)) return std::nullopt;
  return d;
}

std::string range_text(const ParamSpec& s) {
  std::ostringstream out;
  out << "[" << (s.min ? std::to_string(*s.min) : "-inf") << ", "
      << (s.max ? std::to_string(*s.max) : "inf") << "]";
  return out.str();
}

bool in_range(const ParamSpec& s, double v) {
  return (!s.min || v >= *s.min) && (!s.max || v <= *s.max);
}

// Converts one node; returns the problem text on failure.
std::optional<std::string> convert(const YAML::Node& node, const ParamSpec& s, ParamValue& out) {
  const std::string expected = std::string("expected ") + to_string(s.type);
  switch (s.type) {
    case ParamType::Bool: {
      auto b = scalar_as<bool>(node);
      if (!b) return expected + " (true or false)";
      out = *b;
      return std::nullopt;
    }
    case ParamType::Int: {
      auto d = number(node);
      if (!d || std::floor(*d) != *d) return expected;
      if (!in_range(s, *d)) return "value " + node.Scalar() + " out of range " + range_text(s);
      out = static_cast<std::int64_t>(*d);
      return std::nullopt;
    }
    case ParamType::Double: {
      auto d = number(node);
      if (!d) return expected;
      if (!in_range(s, *d)) return "value " + node.Scalar() + " out of range " + range_text(s);
      out = *d;
      return std::nullopt;
    }
    case ParamType::String:
    case ParamType::Path: {
      if (!node.IsScalar()) return expected;
      std::string v = node.Scalar();
      if (!s.choices.empty()) {
        bool found = false;
        std::string all;
        for (const auto& c : s.choices) {
          found = found || c == v;
          all += (all.empty() ? "" : ", ") + c;
        }
        if (!found) return "value '" + v + "' is not one of: " + all;
      }
      out = v;
      return std::nullopt;
    }
    case ParamType::DoubleList: {
      if (!node.IsSequence()) return expected;
      std::vector<double> v;
      for (const auto& e : node) {
        auto d = number(e);
        if (!d) return expected + ", found a non-number element";
        if (!in_range(s, *d)) return "element out of range " + range_text(s);
        v.push_back(*d);
      }
      out = v;
      return std::nullopt;
    }
    case ParamType::StringList: {
      if (!node.IsSequence()) return expected;
      std::vector<std::string> v;
      for (const auto& e : node) {
        if (!e.IsScalar()) return expected + ", found a non-string element";
        v.push_back(e.Scalar());
      }
      out = v;
      return std::nullopt;
    }
    case ParamType::Node: return std::nullopt;
  }
  return expected;
}

}  // namespace

ParamCheck validate_params(const YAML::Node& node, const ParamSpecs& specs,
                           const std::string& file, const std::string& plugin_name,
                           const std::filesystem::path& base_dir) {
  ParamCheck check{Params(base_dir), {}};
  const std::string who = "plugin '" + plugin_name + "': ";
  if (node && !node.IsNull() && !node.IsMap()) {
    check.problems.push_back(at(node, file, who + "parameters must be a map of name: value"));
    return check;
  }
  std::set<std::string> known;
  for (const auto& s : specs) known.insert(s.name);
  if (node && node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (!known.count(key)) {
        std::string names;
        for (const auto& s : specs) names += (names.empty() ? "" : ", ") + s.name;
        check.problems.push_back(at(kv.first, file,
                                    who + "unknown parameter '" + key + "' (known: " +
                                        (names.empty() ? "none" : names) + ")"));
      }
    }
  }
  for (const auto& s : specs) {
    YAML::Node value = node && node.IsMap() ? node[s.name] : YAML::Node();
    if (!value || value.IsNull()) {
      if (s.type == ParamType::Node) continue;
      if (s.default_value) {
        check.params.set(s.name, *s.default_value);
      } else {
        check.problems.push_back(
            at(node, file, who + "missing required parameter '" + s.name + "' (" +
                               to_string(s.type) + ": " + s.description + ")"));
      }
      continue;
    }
    if (s.type == ParamType::Node) {
      check.params.set_node(s.name, value);
      continue;
    }
    ParamValue converted;
    if (auto problem = convert(value, s, converted)) {
      check.problems.push_back(at(value, file, who + "parameter '" + s.name + "': " + *problem));
    } else {
      check.params.set(s.name, std::move(converted));
    }
  }
  return check;
}

}  // namespace sortcell
