#include "sortcell/render/mesh.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace sortcell::render {
namespace fs = std::filesystem;

namespace {

Error file_error(const fs::path& file, int line, const std::string& message) {
  return make_error(Diagnostic{file.string(), line, 0, message}.format());
}

}  // namespace

// ----- images -----

Eigen::Vector3f Image::sample(float s, float t) const {
  if (width <= 0 || height <= 0) return Eigen::Vector3f::Constant(0.5f);
  const float x = std::clamp(s, 0.0f, 1.0f) * static_cast<float>(width - 1);
  const float y = (1.0f - std::clamp(t, 0.0f, 1.0f)) * static_cast<float>(height - 1);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  auto px = [&](int xi, int yi) {
    const std::uint8_t* p = &rgb[(static_cast<std::size_t>(yi) * width + xi) * 3];
    return Eigen::Vector3f(p[0], p[1], p[2]);
  };
  const Eigen::Vector3f top = px(x0, y0) * (1 - fx) + px(x1, y0) * fx;
  const Eigen::Vector3f bottom = px(x0, y1) * (1 - fx) + px(x1, y1) * fx;
  return (top * (1 - fy) + bottom * fy) / 255.0f;
}

Result<Image> read_png(const fs::path& file) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) {
    return file_error(file, 0, std::string("cannot read PNG: ") + png.message);
  }
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    png_image_free(&png);
    return file_error(file, 0, std::string("cannot decode PNG: ") + png.message);
  }
  return image;
}

Status write_png(const fs::path& file, const Image& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, file.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    return file_error(file, 0, std::string("cannot write PNG: ") + png.message);
  }
  return {};
}

Image downscale(const Image& image, int max_side) {
  const int factor = std::max(1, (std::max(image.width, image.height) + max_side - 1) / max_side);
  Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0;
        for (int dy = 0; dy < factor; ++dy) {
          for (int dx = 0; dx < factor; ++dx) {
            sum += image.rgb[((static_cast<std::size_t>(y) * factor + dy) * image.width +
                              x * factor + dx) *
                                 3 +
                             c];
          }
        }
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] =
            static_cast<std::uint8_t>((sum + factor * factor / 2) / (factor * factor));
      }
    }
  }
  return out;
}

// ----- meshes -----

Eigen::AlignedBox3f Mesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& p : positions) box.extend(p);
  return box;
}

void Mesh::compute_normals() {
  normals.assign(positions.size(), Eigen::Vector3f::Zero());
  for (const auto& f : faces) {
    const Eigen::Vector3f n =
        (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]);
    for (int i = 0; i < 3; ++i) normals[f[i]] += n;  // |n| = twice the area: area weighting
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

void Mesh::append(const Mesh& other, const Eigen::Affine3f& transform) {
  const int base = static_cast<int>(positions.size());
  if (normals.size() != positions.size()) compute_normals();
  Mesh copy = other;
  if (copy.normals.size() != copy.positions.size()) copy.compute_normals();
  if (copy.colours.size() != copy.positions.size()) copy.bake_vertex_colours();
  for (std::size_t i = 0; i < copy.positions.size(); ++i) {
    positions.push_back(transform * copy.positions[i]);
    normals.push_back((transform.linear() * copy.normals[i]).normalized());
    colours.push_back(copy.colours[i]);
  }
  for (const auto& f : copy.faces) faces.push_back(f + Eigen::Vector3i::Constant(base));
  colours.resize(positions.size(), Eigen::Vector3f::Constant(0.5f));
  uv.clear();
  texture.reset();
}

void Mesh::bake_vertex_colours() {
  if (!texture || uv.size() != positions.size()) {
    colours.resize(positions.size(), Eigen::Vector3f::Constant(0.5f));
    return;
  }
  colours.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    colours[i] = texture->sample(uv[i].x(), uv[i].y());
}

namespace {

struct PlyProperty {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // non-empty for lists
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

int type_size(const std::string& t) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},   {"int8", 1},    {"uchar", 1},  {"uint8", 1},  {"short", 2}, {"int16", 2},
      {"ushort", 2}, {"uint16", 2},  {"int", 4},    {"int32", 4},  {"uint", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

double decode(const std::string& t, const char* p) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return get(std::int8_t{});
  if (t == "uchar" || t == "uint8") return get(std::uint8_t{});
  if (t == "short" || t == "int16") return get(std::int16_t{});
  if (t == "ushort" || t == "uint16") return get(std::uint16_t{});
  if (t == "int" || t == "int32") return get(std::int32_t{});
  if (t == "uint" || t == "uint32") return get(std::uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

// Reads one value of type `t` from the body (ascii token or little-endian binary).
class PlyBody {
 public:
  PlyBody(std::istream& in, bool binary) : in_(in), binary_(binary) {}
  bool read(const std::string& t, double& value) {
    if (!binary_) return static_cast<bool>(in_ >> value);
    char buf[8];
    const int n = type_size(t);
    if (!in_.read(buf, n)) return false;
    value = decode(t, buf);
    return true;
  }

 private:
  std::istream& in_;
  bool binary_;
};

}  // namespace

Result<Mesh> read_ply(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return file_error(file, 0, "cannot open mesh file");
  std::string line;
  int line_no = 0;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    return file_error(file, 1, "not a PLY file (expected 'ply' on the first line)");
  }
  ++line_no;
  bool binary = false;
  std::vector<PlyElement> elements;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string format;
      words >> format;
      if (format == "binary_little_endian") {
        binary = true;
      } else if (format != "ascii") {
        return file_error(
            file, line_no,
            "unsupported PLY format '" + format + "' (expected ascii or binary_little_endian)");
      }
    } else if (key == "element") {
      PlyElement e;
      words >> e.name >> e.count;
      if (!words) return file_error(file, line_no, "malformed element line");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) return file_error(file, line_no, "property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        words >> p.count_type >> p.type >> p.name;
      } else {
        p.type = type;
        words >> p.name;
      }
      if (!words || type_size(p.type) == 0 ||
          (!p.count_type.empty() && type_size(p.count_type) == 0)) {
        return file_error(file, line_no, "malformed property line '" + line + "'");
      }
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      header_done = true;
      break;
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      return file_error(file, line_no, "unexpected header line '" + line + "'");
    }
  }
  if (!header_done) return file_error(file, line_no, "PLY header has no end_header");

  Mesh mesh;
  PlyBody body(in, binary);
  for (const auto& e : elements) {
    std::map<std::string, int> index;
    for (std::size_t i = 0; i < e.properties.size(); ++i) index[e.properties[i].name] = int(i);
    auto has = [&](const char* n) { return index.count(n) > 0; };
    if (e.name == "vertex") {
      if (!has("x") || !has("y") || !has("z")) {
        return file_error(file, 0, "vertex element has no x, y, z properties");
      }
      const char* su = has("s") ? "s" : has("u") ? "u" : has("texture_u") ? "texture_u" : nullptr;
      const char* tv = has("t") ? "t" : has("v") ? "v" : has("texture_v") ? "texture_v" : nullptr;
      const bool normals = has("nx") && has("ny") && has("nz");
      const bool colours = has("red") && has("green") && has("blue");
      std::vector<double> v(e.properties.size());
      for (std::size_t k = 0; k < e.count; ++k) {
        for (std::size_t i = 0; i < e.properties.size(); ++i) {
          if (!e.properties[i].count_type.empty() || !body.read(e.properties[i].type, v[i])) {
            return file_error(file, 0,
                              "vertex " + std::to_string(k) + " of " + std::to_string(e.count) +
                                  " is truncated or malformed");
          }
        }
        auto at = [&](const char* n) { return static_cast<float>(v[index[n]]); };
        mesh.positions.emplace_back(at("x"), at("y"), at("z"));
        if (normals)
          mesh.normals.emplace_back(Eigen::Vector3f(at("nx"), at("ny"), at("nz")).normalized());
        if (su && tv) mesh.uv.emplace_back(at(su), at(tv));
        if (colours)
          mesh.colours.emplace_back(at("red") / 255, at("green") / 255, at("blue") / 255);
      }
    } else {
      for (std::size_t k = 0; k < e.count; ++k) {
        std::vector<int> polygon;
        for (const auto& p : e.properties) {
          double value = 0;
          if (p.count_type.empty()) {
            if (!body.read(p.type, value)) {
              return file_error(file, 0, e.name + " " + std::to_string(k) + " is truncated");
            }
            continue;
          }
          double n = 0;
          if (!body.read(p.count_type, n) || n < 0 || n > 1000) {
            return file_error(file, 0,
                              e.name + " " + std::to_string(k) + " is truncated or malformed");
          }
          for (int i = 0; i < static_cast<int>(n); ++i) {
            if (!body.read(p.type, value)) {
              return file_error(file, 0, e.name + " " + std::to_string(k) + " is truncated");
            }
            if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
              polygon.push_back(static_cast<int>(value));
            }
          }
        }
        for (std::size_t i = 2; i < polygon.size(); ++i) {
          mesh.faces.emplace_back(polygon[0], polygon[i - 1], polygon[i]);
        }
      }
    }
  }
  const int nv = static_cast<int>(mesh.positions.size());
  for (const auto& f : mesh.faces) {
    if (f.minCoeff() < 0 || f.maxCoeff() >= nv) {
      return file_error(file, 0,
                        "a face refers to a vertex index outside 0.." + std::to_string(nv - 1));
    }
  }
  if (mesh.faces.empty()) return file_error(file, 0, "mesh has no faces");
  if (mesh.normals.empty()) mesh.compute_normals();
  return mesh;
}

Status write_ply(const fs::path& file, const Mesh& mesh) {
  std::ofstream out(file);
  if (!out) return file_error(file, 0, "cannot write mesh file");
  const bool textured = mesh.uv.size() == mesh.positions.size();
  const bool coloured = mesh.colours.size() == mesh.positions.size();
  out << "ply\nformat ascii 1.0\ncomment written by sortcell render\n"
      << "element vertex " << mesh.positions.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
  if (textured) out << "property float s\nproperty float t\n";
  if (coloured) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << mesh.faces.size() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  char buf[160];
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const auto& p = mesh.positions[i];
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", p.x(), p.y(), p.z());
    out << buf;
    if (textured) {
      std::snprintf(buf, sizeof buf, " %.5f %.5f", mesh.uv[i].x(), mesh.uv[i].y());
      out << buf;
    }
    if (coloured) {
      for (int c = 0; c < 3; ++c) {
        out << ' ' << std::lround(std::clamp(mesh.colours[i][c], 0.0f, 1.0f) * 255.0f);
      }
    }
    out << '\n';
  }
  for (const auto& f : mesh.faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  if (!out) return file_error(file, 0, "write failed");
  return {};
}

}  // namespace sortcell::render
