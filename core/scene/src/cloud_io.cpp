#include "sortcell/scene/cloud_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "sortcell/scene/atomic_file.hpp"

namespace sortcell::scene {
namespace {

Error file_error(const std::filesystem::path& path, const std::string& message) {
  return make_error(Diagnostic{path.string(), 0, 0, message}.format());
}

// PCL prints its own messages on the console; ours say the same once, with the file.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

const pcl::PCLPointField* field(const pcl::PCLPointCloud2& blob, const char* name) {
  for (const auto& f : blob.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string field_list(const pcl::PCLPointCloud2& blob) {
  std::string out;
  for (const auto& f : blob.fields) out += (out.empty() ? "" : " ") + f.name;
  return out.empty() ? "none" : out;
}

// Reads one numeric field value of any PCL datatype as a double.
double read_value(const std::uint8_t* p, std::uint8_t datatype) {
  using T = pcl::PCLPointField;
  switch (datatype) {
    case T::INT8: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    case T::UINT8: return *p;
    case T::INT16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case T::UINT16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case T::INT32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case T::UINT32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case T::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case T::FLOAT64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

std::size_t type_size(std::uint8_t datatype) {
  using T = pcl::PCLPointField;
  switch (datatype) {
    case T::INT8: case T::UINT8: return 1;
    case T::INT16: case T::UINT16: return 2;
    case T::INT32: case T::UINT32: case T::FLOAT32: return 4;
    case T::FLOAT64: return 8;
    default: return 0;
  }
}

// Converts any blob with x, y, z (+ rgb/rgba packed, or r g b bytes) to XYZRGBA.
Result<Cloud::Ptr> convert(const std::filesystem::path& path, const pcl::PCLPointCloud2& blob) {
  const pcl::PCLPointField* xyz[3] = {field(blob, "x"), field(blob, "y"), field(blob, "z")};
  for (const auto* f : xyz) {
    if (!f || type_size(f->datatype) == 0) {
      return file_error(path, "the cloud has no usable x, y, z fields (fields: " +
                                  field_list(blob) + ")");
    }
  }
  const pcl::PCLPointField* packed = field(blob, "rgba");
  if (!packed) packed = field(blob, "rgb");
  if (packed && type_size(packed->datatype) != 4) packed = nullptr;
  const pcl::PCLPointField* channels[3] = {field(blob, "r"), field(blob, "g"), field(blob, "b")};
  if (!channels[0]) {
    channels[0] = field(blob, "red");
    channels[1] = field(blob, "green");
    channels[2] = field(blob, "blue");
  }
  const bool has_channels = channels[0] && channels[1] && channels[2];

  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.point_step == 0 || blob.data.size() < n * blob.point_step) {
    return file_error(path, fmt::format("the cloud's data is shorter than its header says "
                                        "({} points of {} bytes)", n, blob.point_step));
  }
  for (const auto& f : blob.fields) {
    if (f.offset + type_size(f.datatype) * std::max<std::uint32_t>(f.count, 1) > blob.point_step) {
      return file_error(path, "field '" + f.name + "' lies outside the point's bytes");
    }
  }
  auto cloud = std::make_shared<Cloud>();
  cloud->resize(n);
  cloud->width = blob.width;
  cloud->height = blob.height;
  cloud->is_dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = blob.data.data() + i * blob.point_step;
    auto& out = (*cloud)[i];
    out.x = static_cast<float>(read_value(p + xyz[0]->offset, xyz[0]->datatype));
    out.y = static_cast<float>(read_value(p + xyz[1]->offset, xyz[1]->datatype));
    out.z = static_cast<float>(read_value(p + xyz[2]->offset, xyz[2]->datatype));
    if (!std::isfinite(out.x) || !std::isfinite(out.y) || !std::isfinite(out.z)) {
      out.x = out.y = out.z = std::numeric_limits<float>::quiet_NaN();
      cloud->is_dense = false;
    }
    if (packed) {
      std::uint32_t rgba;
      std::memcpy(&rgba, p + packed->offset, 4);
      out.rgba = rgba;
    } else if (has_channels) {
      std::uint8_t* dest[3] = {&out.r, &out.g, &out.b};
      for (int c = 0; c < 3; ++c) {
        double v = read_value(p + channels[c]->offset, channels[c]->datatype);
        if (channels[c]->datatype == pcl::PCLPointField::FLOAT32 ||
            channels[c]->datatype == pcl::PCLPointField::FLOAT64) {
          v *= 255.0;  // float channels are 0..1
        }
        *dest[c] = static_cast<std::uint8_t>(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 255.0));
      }
    } else {
      out.r = out.g = out.b = 0;
    }
    out.a = 255;  // files often store alpha 0; it must not hide the colour
  }
  return cloud;
}

enum class Format { Pcd, Ply };

std::optional<Format> sniff(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[64] = {};
  in.read(head, sizeof(head) - 1);
  const std::string text(head, static_cast<std::size_t>(in.gcount()));
  if (text.rfind("ply", 0) == 0) return Format::Ply;
  // A PCD header starts with comments or one of its keywords.
  for (const char* key : {"#", "VERSION", "FIELDS"}) {
    if (text.rfind(key, 0) == 0) return Format::Pcd;
  }
  return std::nullopt;
}

// A header that declares more points than the file can hold (binary: the point's bytes
// each, ASCII: at least 2 bytes each, compressed: LZF shrinks about 100 times at most),
// found before PCL allocates them.
std::optional<std::string> declared_size_problem(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  long long points = -1, width = 1, height = 1, step = 0;
  std::vector<long long> sizes, counts;
  std::string line, data;
  std::uintmax_t header_bytes = 0;
  while (data.empty() && std::getline(in, line)) {
    header_bytes += line.size() + 1;
    std::istringstream words(line);
    std::string key;
    words >> key;
    long long v = 0;
    if (key == "POINTS") words >> points;
    if (key == "WIDTH") words >> width;
    if (key == "HEIGHT") words >> height;
    if (key == "SIZE") while (words >> v) sizes.push_back(v);
    if (key == "COUNT") while (words >> v) counts.push_back(v);
    if (key == "DATA") words >> data;
  }
  if (data.empty()) return std::nullopt;  // PCL reports the malformed header
  if (points < 0) points = width * height;
  if (points < 0 || width < 0 || height < 0) return "malformed PCD header (a negative size)";
  for (std::size_t i = 0; i < sizes.size(); ++i)
    step += std::max(0LL, sizes[i]) * (i < counts.size() ? std::max(1LL, counts[i]) : 1);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  const double body = size > header_bytes ? static_cast<double>(size - header_bytes) : 0.0;
  const double need = static_cast<double>(points) * (data == "ascii"                ? 2.0
                                                     : data == "binary_compressed" ? step / 128.0
                                                                                   : step);
  if (need > body)
    return fmt::format("truncated PCD: the header declares {} points, the file holds fewer",
                       points);
  return std::nullopt;
}

// PCL reads a word of an ASCII body as 0 (atof), so a file of words would pass as points:
// the first word that is not a number (or nan), at its line and column.
std::optional<Diagnostic> first_non_number(const std::filesystem::path& path,
                                           std::uintmax_t data_index) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t start = std::min<std::size_t>(data_index, text.size());
  int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + start, '\n'));
  std::size_t line_start = text.rfind('\n', start == 0 ? 0 : start - 1);
  line_start = line_start == std::string::npos ? 0 : line_start + 1;
  for (std::size_t i = start; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && !std::strchr(" \t\r\n", text[end])) ++end;
    const char* first = text.data() + i + (c == '+' ? 1 : 0);
    double value = 0;
    const auto [ptr, err] = std::from_chars(first, text.data() + end, value);
    if (err != std::errc() || ptr != text.data() + end) {
      const std::string word = text.substr(i, std::min<std::size_t>(end - i, 40));
      return Diagnostic{path.string(), line, static_cast<int>(i - line_start) + 1,
                        "'" + word + "' is not a number (the DATA section holds numbers only)"};
    }
    i = end;
  }
  return std::nullopt;
}

}  // namespace

std::size_t count_finite(const Cloud& cloud) {
  std::size_t n = 0;
  for (const auto& p : cloud) n += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  return n;
}

Result<Cloud::Ptr> load_cloud(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return file_error(path, "no such file");
  if (!std::filesystem::is_regular_file(status)) return file_error(path, "not a regular file");
  if (std::filesystem::file_size(path, ec) == 0) return file_error(path, "the file is empty");
  const auto format = sniff(path);
  if (!format) {
    return file_error(path, "not a PCD or PLY file (expected a PCD header or 'ply' at the start)");
  }
  pcl::PCLPointCloud2 blob;
  {
    QuietPcl quiet;
    if (*format == Format::Pcd) {
      pcl::PCDReader reader;
      Eigen::Vector4f origin;
      Eigen::Quaternionf orientation;
      int version = 0, data_type = 0;
      unsigned int data_index = 0;
      // The header alone first: a broken header and a broken body get different messages.
      // PCL's readHeader allocates POINTS x the point's bytes: check that first.
      if (auto problem = declared_size_problem(path)) return file_error(path, *problem);
      int header = -1;
      try {
        header = reader.readHeader(path.string(), blob, origin, orientation, version, data_type,
                                   data_index);
      } catch (const std::exception&) {  // std::bad_alloc, std::length_error inside PCL
      }
      if (header < 0) return file_error(path, "malformed PCD header");
      const std::size_t declared = static_cast<std::size_t>(blob.width) * blob.height;
      // PCL's read() dereferences a null buffer for a header without fields or points.
      if (blob.fields.empty()) return file_error(path, "malformed PCD header");
      if (declared == 0) return file_error(path, "the cloud is empty (no finite point)");
      // A COUNT of -1 reads as 4294967295 and sends PCL's binary reader past its buffer.
      for (const auto& f : blob.fields) {
        const std::uint64_t end = f.offset + std::uint64_t{type_size(f.datatype)} * f.count;
        if (f.count == 0 || type_size(f.datatype) == 0 || end > blob.point_step) {
          return file_error(path, "malformed PCD header: field '" + f.name +
                                      "' has a bad SIZE, TYPE or COUNT");
        }
      }
      if (data_type == 0) {
        if (auto bad = first_non_number(path, data_index)) return make_error(bad->format());
      }
      blob = pcl::PCLPointCloud2();
      int rc = -1;
      try {
        rc = reader.read(path.string(), blob, origin, orientation, version);
      } catch (const std::exception&) {  // std::bad_alloc, std::length_error inside PCL
      }
      if (rc < 0) {
        return file_error(path, fmt::format("cannot read the PCD data (truncated or corrupt; "
                                            "the header declares {} points)", declared));
      }
      if (static_cast<std::size_t>(blob.width) * blob.height != declared ||
          blob.data.size() < declared * blob.point_step) {
        return file_error(path, fmt::format("truncated PCD: the header declares {} points, "
                                            "the file holds fewer", declared));
      }
    } else {
      pcl::PLYReader reader;
      if (reader.read(path.string(), blob) < 0) {
        return file_error(path, "cannot read the PLY file (malformed or truncated)");
      }
    }
  }
  auto cloud = convert(path, blob);
  if (!cloud) return cloud;
  if ((*cloud)->empty() || count_finite(**cloud) == 0) {
    return file_error(path, "the cloud is empty (no finite point)");
  }
  return cloud;
}

Status save_cloud_binary(const std::filesystem::path& path, const Cloud& cloud) {
  // PCL writes to a path; write beside the target and rename, so readers never see half a file.
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::string name = ".";  // appended piecewise: GCC 12's -Wrestrict false positive
  name += path.filename().string();
  name += ".tmp";
  const auto tmp = path.parent_path() / name;
  pcl::PCDWriter writer;
  int rc;
  {
    QuietPcl quiet;
    rc = cloud.empty() ? -1 : writer.writeBinary(tmp.string(), cloud);
  }
  if (rc < 0) {
    std::filesystem::remove(tmp, ec);
    return file_error(path, cloud.empty() ? "refusing to write an empty cloud" : "cannot write");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) return file_error(path, "cannot replace: " + ec.message());
  return {};
}

Cloud::Ptr to_robot_frame(const Cloud& cloud, const Camera& camera) {
  auto out = std::make_shared<Cloud>(cloud);
  const Eigen::Affine3f t(camera.T_robot_camera.matrix().cast<float>());
  for (auto& p : *out) {
    if (!std::isfinite(p.x)) continue;
    p.getVector3fMap() = t * p.getVector3fMap();
  }
  return out;
}

}  // namespace sortcell::scene
