// Declared plugin parameters and the validated values handed to configure().
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sortcell/result.hpp"

namespace sortcell {

enum class ParamType { Bool, Int, Double, String, Path, DoubleList, StringList, Node };

const char* to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::vector<std::string>>;

// One declared parameter. No default means the key is required.
// Node parameters carry a free-form YAML subtree that the plugin checks itself
// (with the node's Mark() for line and column).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::String;
  std::optional<ParamValue> default_value;
  std::string description;
  std::optional<double> min;          // Int, Double, DoubleList elements
  std::optional<double> max;
  std::vector<std::string> choices;   // String: allowed values, empty = any
};

// Builders that keep declarations one line each.
ParamSpec param_bool(std::string name, bool def, std::string description);
ParamSpec param_int(std::string name, std::int64_t def, std::int64_t min, std::int64_t max,
                    std::string description);
ParamSpec param_double(std::string name, double def, double min, double max,
                       std::string description);
ParamSpec param_string(std::string name, std::string def, std::string description,
                       std::vector<std::string> choices = {});
// An optional path ("" when not given, unless `def`); required(param_path(...)) demands one.
ParamSpec param_path(std::string name, std::optional<std::string> def, std::string description);
ParamSpec param_doubles(std::string name, std::vector<double> def, std::string description);
ParamSpec param_strings(std::string name, std::vector<std::string> def, std::string description);
ParamSpec param_node(std::string name, std::string description);  // optional free-form YAML
ParamSpec required(ParamSpec spec);                                // drops the default

using ParamSpecs = std::vector<ParamSpec>;

class Params {
 public:
  Params() = default;
  explicit Params(std::filesystem::path base_dir) : base_dir_(std::move(base_dir)) {}

  bool has(const std::string& name) const { return values_.count(name) || nodes_.count(name); }
  template <class T>
  const T& get(const std::string& name) const {
    return std::get<T>(values_.at(name));
  }
  bool get_bool(const std::string& name) const { return get<bool>(name); }
  std::int64_t get_int(const std::string& name) const { return get<std::int64_t>(name); }
  double get_double(const std::string& name) const { return get<double>(name); }
  const std::string& get_string(const std::string& name) const { return get<std::string>(name); }
  // A Path parameter resolved against the folder of the file that set it.
  std::filesystem::path get_path(const std::string& name) const;
  const std::vector<double>& get_doubles(const std::string& name) const {
    return get<std::vector<double>>(name);
  }
  const std::vector<std::string>& get_strings(const std::string& name) const {
    return get<std::vector<std::string>>(name);
  }
  // A Node parameter; an empty (Null) node when it was not given.
  YAML::Node get_node(const std::string& name) const;

  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  void set_node(const std::string& name, YAML::Node node) { nodes_[name] = std::move(node); }
  const std::filesystem::path& base_dir() const { return base_dir_; }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  std::filesystem::path base_dir_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, YAML::Node> nodes_;
};

// Checks a YAML map of parameters against their declaration. Every problem is
// reported (unknown key, wrong type, out of range, missing required key), each
// as a Diagnostic naming `file` and the node's line and column.
struct ParamCheck {
  Params params;
  std::vector<Diagnostic> problems;
  bool ok() const { return problems.empty(); }
};
ParamCheck validate_params(const YAML::Node& node, const ParamSpecs& specs,
                           const std::string& file, const std::string& plugin_name,
                           const std::filesystem::path& base_dir);

std::string format_value(const ParamValue& value);

}  // namespace sortcell
