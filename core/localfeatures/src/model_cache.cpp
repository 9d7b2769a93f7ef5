#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "model_features.hpp"
#include "sortcell/scene/atomic_file.hpp"
#include "sortcell/scene/cache_file.hpp"

namespace sortcell::localfeatures::detail {
namespace {

constexpr std::uint32_t kMagic = 0x464c4353u;  // "SCLF"
constexpr std::uint32_t kVersion = 1;

}  // namespace

using scene::cache::get;
using scene::cache::put;

std::string cache_key(const Model& model, const Options& o) {
  scene::cache::Hasher fnv;
  fnv.value(kVersion);
  for (const auto& p : model.cloud->points) {
    fnv.value(p.x), fnv.value(p.y), fnv.value(p.z), fnv.value(p.rgba);
  }
  // Only the options that shape a model's features.
  fnv.value(o.descriptor), fnv.value(o.voxel), fnv.value(o.normal_radius);
  fnv.value(o.keypoints), fnv.value(o.iss_salient_radius), fnv.value(o.iss_nonmax_radius);
  fnv.value(o.iss_threshold21), fnv.value(o.iss_threshold32), fnv.value(o.iss_min_neighbours);
  fnv.value(o.keypoint_spacing), fnv.value(o.min_region_keypoints);
  fnv.value(o.descriptor_radius);
  std::ostringstream key;
  std::string id;
  for (char c : model.id) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  key << id << '-' << to_string(o.descriptor) << '-' << std::hex << std::setw(16)
      << std::setfill('0') << fnv.h;
  return key.str();
}

std::optional<ModelFeatures> read_cache(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint32_t magic = 0, version = 0, points = 0, keypoints = 0, dimension = 0;
  std::uint8_t coloured = 0;
  if (!get(in, magic) || magic != kMagic || !get(in, version) || version != kVersion ||
      !get(in, points) || !get(in, coloured))
    return std::nullopt;
  ModelFeatures f;
  f.coloured = coloured != 0;
  f.cloud = std::make_shared<Cloud>();
  f.normals = std::make_shared<Normals>();
  f.cloud->resize(points);
  f.normals->resize(points);
  for (std::uint32_t i = 0; i < points; ++i) {
    auto& p = (*f.cloud)[i];
    auto& n = (*f.normals)[i];
    if (!get(in, p.x) || !get(in, p.y) || !get(in, p.z) || !get(in, p.rgba) ||
        !get(in, n.normal_x) || !get(in, n.normal_y) || !get(in, n.normal_z))
      return std::nullopt;
  }
  if (!get(in, keypoints) || !get(in, dimension)) return std::nullopt;
  f.keypoints.resize(keypoints);
  for (auto& k : f.keypoints)
    if (!get(in, k) || k < 0 || static_cast<std::uint32_t>(k) >= points) return std::nullopt;
  f.descriptors.dimension = static_cast<int>(dimension);
  f.descriptors.values.resize(static_cast<std::size_t>(keypoints) * dimension);
  if (!in.read(reinterpret_cast<char*>(f.descriptors.values.data()),
               static_cast<std::streamsize>(f.descriptors.values.size() * sizeof(float))))
    return std::nullopt;
  return f;
}

Status write_cache(const std::filesystem::path& file, const ModelFeatures& f) {
  std::ostringstream out;
  put(out, kMagic), put(out, kVersion);
  put(out, static_cast<std::uint32_t>(f.cloud->size()));
  put(out, static_cast<std::uint8_t>(f.coloured));
  for (std::size_t i = 0; i < f.cloud->size(); ++i) {
    const auto& p = (*f.cloud)[i];
    const auto& n = (*f.normals)[i];
    put(out, p.x), put(out, p.y), put(out, p.z), put(out, p.rgba);
    put(out, n.normal_x), put(out, n.normal_y), put(out, n.normal_z);
  }
  put(out, static_cast<std::uint32_t>(f.keypoints.size()));
  put(out, static_cast<std::uint32_t>(f.descriptors.dimension));
  for (int k : f.keypoints) put(out, static_cast<std::int32_t>(k));
  out.write(reinterpret_cast<const char*>(f.descriptors.values.data()),
            static_cast<std::streamsize>(f.descriptors.values.size() * sizeof(float)));
  return scene::write_file_atomic(file, out.str());
}

}  // namespace sortcell::localfeatures::detail
