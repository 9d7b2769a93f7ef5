#include "sortcell/scene/semantic_map_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <pugixml.hpp>

#include "sortcell/scene/atomic_file.hpp"

namespace sortcell::scene {
namespace {

// 1-based line and column of a byte offset.
std::pair<int, int> line_column(const std::string& text, std::ptrdiff_t offset) {
  int line = 1, column = 1;
  const auto end = std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text.size()));
  for (std::ptrdiff_t i = 0; i < end; ++i) {
    if (text[static_cast<std::size_t>(i)] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

class Reader {
 public:
  Reader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  Error at(std::ptrdiff_t offset, const std::string& message) const {
    auto [line, column] = line_column(text_, offset);
    return make_error(Diagnostic{file_, line, column, message}.format());
  }
  // pugixml's offset of an element is that of its name; the diagnostic points at its '<'.
  Error at(const pugi::xml_node& node, const std::string& message) const {
    return at(std::max<std::ptrdiff_t>(0, node.offset_debug() - 1), message);
  }

  Result<double> number(const pugi::xml_node& node, const pugi::xml_attribute& attr) const {
    const std::string value = attr.value();
    double out = 0;
    const char* begin = value.c_str();
    const char* end = begin + value.size();
    auto [ptr, ec] = std::from_chars(begin, end, out);
    if (ec != std::errc() || ptr != end || value.empty() || !std::isfinite(out)) {
      return at(node, fmt::format("attribute {}=\"{}\": expected a number", attr.name(), value));
    }
    return out;
  }

 private:
  const std::string& text_;
  const std::string& file_;
};

// Attributes the reader turns into SceneObject fields.
const std::set<std::string>& known_attributes() {
  static const std::set<std::string> known{
      "id", "category", "name", "colour", "shape", "size", "location", "model", "x", "y", "z",
      "qx", "qy", "qz", "qw", "length", "width", "height", "confidence"};
  return known;
}

}  // namespace

Result<SemanticMap> parse_semantic_map(const std::string& xml, const std::string& file_name) {
  Reader reader(xml, file_name);
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default);
  if (!parsed) return reader.at(parsed.offset, std::string("malformed XML: ") + parsed.description());

  const auto root = doc.document_element();
  if (!root || std::string(root.name()) != "semantic_map") {
    return reader.at(root ? std::max<std::ptrdiff_t>(0, root.offset_debug() - 1) : 0,
                     std::string("expected the root element <semantic_map>, found <") +
                         (root ? root.name() : "") + ">");
  }
  SemanticMap map;
  if (auto frame = root.attribute("frame")) {
    // Poses are used as robot coordinates: a map in another frame would send the arm astray.
    if (std::string(frame.value()) != "robot")
      return reader.at(root, fmt::format("frame=\"{}\": the semantic map must be in the robot "
                                         "frame (frame=\"robot\")", frame.value()));
    map.frame = frame.value();
  }
  if (auto stamp = root.attribute("stamp")) {
    auto v = reader.number(root, stamp);
    if (!v) return v.error();
    map.stamp = *v;
  }
  std::set<int> ids;
  for (const auto& node : root.children()) {
    if (node.type() != pugi::node_element) continue;
    if (std::string(node.name()) != "object") {
      return reader.at(node, std::string("unexpected element <") + node.name() +
                                 "> (expected <object>)");
    }
    SceneObject o;
    for (const char* required : {"id", "category", "name", "x", "y", "z"}) {
      if (!node.attribute(required)) {
        return reader.at(node, std::string("<object> lacks the attribute '") + required + "'");
      }
    }
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q(1, 0, 0, 0);
    for (const auto& attr : node.attributes()) {
      const std::string key = attr.name();
      if (!known_attributes().count(key)) {
        o.extra[key] = attr.value();
        continue;
      }
      const bool numeric = key == "id" || key.size() == 1 || key[0] == 'q' || key == "length" ||
                           key == "width" || key == "height" || key == "confidence";
      if (!numeric) {
        std::string* field = key == "category" ? &o.category
                             : key == "name"   ? &o.name
                             : key == "colour" ? &o.colour
                             : key == "shape"  ? &o.shape
                             : key == "size"   ? &o.size_class
                             : key == "location" ? &o.location
                                                 : &o.model;
        *field = attr.value();
        continue;
      }
      auto v = reader.number(node, attr);
      if (!v) return v.error();
      if (key == "id") {
        if (std::floor(*v) != *v || std::abs(*v) > 1e9) {
          return reader.at(node, fmt::format("attribute id=\"{}\": expected an integer", attr.value()));
        }
        o.id = static_cast<int>(*v);
      } else if (key == "x") {
        t.x() = *v;
      } else if (key == "y") {
        t.y() = *v;
      } else if (key == "z") {
        t.z() = *v;
      } else if (key == "qx") {
        q.x() = *v;
      } else if (key == "qy") {
        q.y() = *v;
      } else if (key == "qz") {
        q.z() = *v;
      } else if (key == "qw") {
        q.w() = *v;
      } else if (key == "length") {
        o.extents.x() = *v;
      } else if (key == "width") {
        o.extents.y() = *v;
      } else if (key == "height") {
        o.extents.z() = *v;
      } else {
        o.confidence = *v;
      }
    }
    if (!ids.insert(o.id).second) {
      return reader.at(node, fmt::format("object id {} appears twice", o.id));
    }
    if (q.norm() < 1e-9) return reader.at(node, "the quaternion qx qy qz qw has zero length");
    if (o.extents.minCoeff() < 0) return reader.at(node, "length, width, height must not be negative");
    o.pose = Eigen::Isometry3d::Identity();
    o.pose.linear() = q.normalized().toRotationMatrix();
    o.pose.translation() = t;
    map.objects.push_back(std::move(o));
  }
  return map;
}

Result<SemanticMap> read_semantic_map(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Diagnostic{path.string(), 0, 0, "cannot open file"}.format());
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_semantic_map(buffer.str(), path.string());
}

std::string format_semantic_map(const SemanticMap& map) {
  pugi::xml_document doc;
  auto root = doc.append_child("semantic_map");
  root.append_attribute("frame").set_value(map.frame.c_str());
  root.append_attribute("stamp").set_value(fmt::format("{}", map.stamp).c_str());
  for (const auto& o : map.objects) {
    auto node = root.append_child("object");
    auto text = [&](const char* key, const std::string& value, bool always = false) {
      if (always || !value.empty()) node.append_attribute(key).set_value(value.c_str());
    };
    auto number = [&](const char* key, double value) {
      node.append_attribute(key).set_value(fmt::format("{}", value).c_str());
    };
    number("id", o.id);
    text("category", o.category, true);
    text("name", o.name, true);
    text("colour", o.colour);
    text("shape", o.shape);
    text("size", o.size_class);
    text("location", o.location);
    const Eigen::Vector3d t = o.pose.translation();
    const Eigen::Quaterniond q(o.pose.rotation());
    number("x", t.x());
    number("y", t.y());
    number("z", t.z());
    number("qx", q.x());
    number("qy", q.y());
    number("qz", q.z());
    number("qw", q.w());
    number("length", o.extents.x());
    number("width", o.extents.y());
    number("height", o.extents.z());
    number("confidence", o.confidence);
    text("model", o.model);
    for (const auto& [key, value] : o.extra) {
      if (!known_attributes().count(key)) text(key.c_str(), value, true);
    }
  }
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

Status write_semantic_map(const std::filesystem::path& path, const SemanticMap& map) {
  return write_file_atomic(path, format_semantic_map(map));
}

}  // namespace sortcell::scene
