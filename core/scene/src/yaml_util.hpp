// Small helpers for reading YAML with `FILE:LINE:COL: error:` diagnostics.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sortcell/result.hpp"

namespace sortcell::scene::detail {

inline std::string diag(const std::string& file, const YAML::Node& node, const std::string& msg) {
  Diagnostic d{file, 0, 0, msg};
  if (node.IsDefined() && node.Mark().line >= 0) {
    d.line = node.Mark().line + 1;
    d.column = node.Mark().column + 1;
  }
  return d.format();
}

inline std::string diag(const std::string& file, const YAML::Mark& mark, const std::string& msg) {
  Diagnostic d{file, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0,
               msg};
  return d.format();
}

// Loads a YAML file; parse errors carry the parser's line and column.
inline Result<YAML::Node> load_yaml_file(const std::string& file) {
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    return make_error(Diagnostic{file, 0, 0, "cannot open file"}.format());
  } catch (const YAML::Exception& e) {
    return make_error(diag(file, e.mark, e.msg));
  }
}

inline Result<double> get_number(const std::string& file, const YAML::Node& node,
                                 const std::string& what) {
  if (!node.IsScalar()) return make_error(diag(file, node, what + ": expected a number"));
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return make_error(diag(file, node, what + ": expected a number, found '" +
                                           node.Scalar() + "'"));
  }
}

inline Result<std::string> get_string(const std::string& file, const YAML::Node& node,
                                      const std::string& what) {
  if (!node.IsScalar()) return make_error(diag(file, node, what + ": expected a string"));
  return node.Scalar();
}

inline Result<bool> get_bool(const std::string& file, const YAML::Node& node,
                             const std::string& what) {
  if (node.IsScalar()) {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  return make_error(diag(file, node, what + ": expected true or false"));
}

inline Result<std::vector<double>> get_numbers(const std::string& file, const YAML::Node& node,
                                               const std::string& what) {
  if (!node.IsSequence()) return make_error(diag(file, node, what + ": expected a list of numbers"));
  std::vector<double> out;
  for (const auto& item : node) {
    auto v = get_number(file, item, what);
    if (!v) return v.error();
    out.push_back(*v);
  }
  return out;
}

}  // namespace sortcell::scene::detail
