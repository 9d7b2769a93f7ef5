#include "view_library.hpp"

#include <algorithm>
#include <cmath>
#include <flann/flann.hpp>
#include <fstream>
#include <sstream>

#include "sortcell/perception/views.hpp"
#include "sortcell/scene/cache_file.hpp"

namespace sortcell::global {
namespace {

constexpr std::uint32_t kCacheVersion = 4;
constexpr std::size_t kMaxBins = 100000;  // longest histogram a cache file may hold

using scene::cache::get;
using scene::cache::get_vector;
using scene::cache::Hasher;
using scene::cache::put;
using scene::cache::put_vector;

std::uint64_t cache_key(const scene::ModelLibrary& library, const ViewOptions& v,
                        const MeasureOptions& m) {
  Hasher h;
  h.value(kCacheVersion);
  for (const auto& model : library.models) {
    h.text(model.id);
    h.value(model.cloud->size());
    for (const auto& p : *model.cloud) {
      h.value(p.x), h.value(p.y), h.value(p.z), h.value(p.rgba);
    }
    h.value(model.box_centre);
    h.value(model.extents);
  }
  h.value(v.count), h.value(v.min_elevation_deg), h.value(v.distance), h.value(v.min_height);
  h.value(m.colour.hue_bins), h.value(m.colour.sat_bins), h.value(m.colour.grey_bins);
  h.value(m.colour.grey_saturation), h.value(m.colour.black_value), h.value(m.colour.colour_noise);
  h.value(m.descriptor.kind), h.value(m.descriptor.voxel), h.value(m.descriptor.normal_radius);
  h.value(m.percentile);
  return h.h;
}

// Views at scale 1 only: the other scales are the same measurement embedded scaled.
void write_cache(const std::filesystem::path& file, std::uint64_t key,
                 const std::vector<View>& views) {
  scene::cache::write_file(file, [&](std::ostream& out) {
    put(out, kCacheVersion);
    put(out, key);
    put(out, static_cast<std::uint32_t>(views.size()));
    for (const auto& v : views) {
      put(out, v.model);
      const auto& m = v.measurement;
      put(out, m.height), put(out, m.major), put(out, m.minor);
      put(out, m.axes), put(out, m.centroid);
      put_vector(out, m.colour);
      put_vector(out, m.shape);
      put(out, m.flatness);
      put(out, v.R_frame_model), put(out, v.centre_offset), put(out, v.elevation);
    }
  });
}

bool read_cache(const std::filesystem::path& file, std::uint64_t key, std::size_t models,
                std::vector<View>& views) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::uint32_t version = 0, count = 0;
  std::uint64_t stored = 0;
  if (!get(in, version) || version != kCacheVersion || !get(in, stored) || stored != key ||
      !get(in, count))
    return false;
  views.clear();
  for (std::uint32_t i = 0; i < count; ++i) {
    View v;
    auto& m = v.measurement;
    if (!get(in, v.model) || v.model < 0 || static_cast<std::size_t>(v.model) >= models ||
        !get(in, m.height) || !get(in, m.major) || !get(in, m.minor) || !get(in, m.axes) ||
        !get(in, m.centroid) || !get_vector(in, m.colour, kMaxBins) ||
        !get_vector(in, m.shape, kMaxBins) || !get(in, m.flatness) || !get(in, v.R_frame_model) ||
        !get(in, v.centre_offset) || !get(in, v.elevation))
      return false;
    views.push_back(std::move(v));
  }
  return true;
}

}  // namespace

struct ViewLibrary::Index {
  std::vector<float> data;
  std::size_t dim = 0;
  std::vector<std::size_t> view_of_row;  // row -> index into views_scaled
  std::vector<View> scaled;              // one entry per (view, scale)
  std::unique_ptr<flann::Index<flann::L2<float>>> tree;
};

ViewLibrary::ViewLibrary() = default;
ViewLibrary::~ViewLibrary() = default;
ViewLibrary::ViewLibrary(ViewLibrary&&) noexcept = default;
ViewLibrary& ViewLibrary::operator=(ViewLibrary&&) noexcept = default;

Result<ViewLibrary> ViewLibrary::build(scene::ModelLibrary library, const ViewOptions& options,
                                       const MeasureOptions& measure_options,
                                       const EmbeddingWeights& weights,
                                       const std::filesystem::path& cache_dir,
                                       spdlog::logger& log) {
  ViewLibrary lib;
  if (library.models.empty())
    return make_error("model library " + library.dir.string() + " holds no model");
  lib.measure_ = measure_options;
  lib.weights_ = weights;
  for (const auto& model : library.models) {
    if (!model.cloud || model.cloud->empty())
      return make_error("model '" + model.id + "' has an empty cloud");
    // The table under the model: the bottom of its box. Its lowest point is not:
    // a model built from views above the table has no underside (its lowest points
    // lie a centimetre or more above the table), and measuring view heights from
    // there would make every view too short.
    double bottom = std::numeric_limits<double>::infinity();
    if (model.extents.z() > 0) {
      bottom = model.box_centre.z() - 0.5 * model.extents.z();
    } else {
      for (const auto& p : *model.cloud)
        if (std::isfinite(p.z)) bottom = std::min(bottom, static_cast<double>(p.z));
    }
    lib.bottoms_.push_back(bottom);
    lib.aligners_.emplace_back(model.cloud, cache_dir);
    const Cloud::ConstPtr whole = with_underside(*model.cloud, bottom);
    lib.whole_.push_back({whole, ModelAligner(whole, cache_dir)});
  }

  const std::uint64_t key = cache_key(library, options, measure_options);
  std::ostringstream name;
  name << "global-views-" << std::hex << key << ".bin";
  const std::filesystem::path cache_file =
      cache_dir.empty() ? std::filesystem::path() : cache_dir / "global" / name.str();
  std::vector<View> views;
  if (!cache_file.empty() && read_cache(cache_file, key, library.models.size(), views)) {
    lib.from_cache_ = true;
    log.debug("read {} model views from {}", views.size(), cache_file.string());
  } else {
    perception::ViewOptions render;
    render.distance = options.distance;
    for (std::size_t m = 0; m < library.models.size(); ++m) {
      const auto& model = library.models[m];
      const double bottom = lib.bottoms_[m];
      for (const auto& pose : perception::view_poses(model.box_centre, options.count,
                                                     options.distance, options.min_elevation_deg)) {
        auto seen = perception::render_view(*model.cloud, pose, render);
        Cloud kept;
        for (const auto& p : *seen)
          if (p.z - bottom > options.min_height) kept.push_back(p);
        if (kept.size() < 10) continue;
        TableFrame table;
        table.up = Eigen::Vector3d::UnitZ();
        table.offset = -bottom;
        table.camera = pose.translation();
        View v;
        v.model = static_cast<int>(m);
        v.elevation = table.camera_elevation(model.box_centre);
        v.measurement = measure(kept, table, measure_options);
        v.R_frame_model = v.measurement.axes.transpose();
        const Eigen::Vector3d f = v.measurement.to_frame(model.box_centre, table);
        v.centre_offset = {f.x() - v.measurement.centroid.x(), f.y() - v.measurement.centroid.y(),
                           f.z()};
        views.push_back(std::move(v));
      }
    }
    if (!cache_file.empty()) write_cache(cache_file, key, views);
    log.debug("rendered {} model views", views.size());
  }
  if (views.empty()) return make_error("no usable view of any model could be rendered");

  for (const auto& v : views)
    lib.shape_bins_ = std::max(lib.shape_bins_, v.measurement.shape.size());
  auto index = std::make_unique<Index>();
  for (const auto& v : views)
    for (double s : options.scales) {
      View scaled = v;
      scaled.scale = s;
      const auto e = embed(v.measurement, s, weights, measure_options.colour, lib.shape_bins_);
      index->dim = e.size();
      index->data.insert(index->data.end(), e.begin(), e.end());
      index->scaled.push_back(std::move(scaled));
    }
  flann::Matrix<float> data(index->data.data(), index->scaled.size(), index->dim);
  index->tree =
      std::make_unique<flann::Index<flann::L2<float>>>(data, flann::KDTreeSingleIndexParams(15));
  index->tree->buildIndex();
  lib.views_ = std::move(views);
  lib.index_ = std::move(index);
  lib.library_ = std::move(library);
  return lib;
}

double ViewLibrary::flattest_view(int index, double elevation, double window) const {
  double near = std::numeric_limits<double>::infinity(), all = near;
  for (const auto& v : views_) {
    if (v.model != index) continue;
    all = std::min(all, v.measurement.flatness);
    if (window > 0 && std::abs(v.elevation - elevation) <= window)
      near = std::min(near, v.measurement.flatness);
  }
  return std::isfinite(near) ? near : all;
}

std::vector<Match> ViewLibrary::nearest(const Measurement& cluster, int k) const {
  std::vector<float> q = embed(cluster, 1.0, weights_, measure_.colour, shape_bins_);
  k = std::min<int>(k, static_cast<int>(index_->scaled.size()));
  std::vector<int> idx(static_cast<std::size_t>(k));
  std::vector<float> dist(static_cast<std::size_t>(k));
  flann::Matrix<float> query(q.data(), 1, q.size());
  flann::Matrix<int> indices(idx.data(), 1, idx.size());
  flann::Matrix<float> dists(dist.data(), 1, dist.size());
  index_->tree->knnSearch(query, indices, dists, k, flann::SearchParams(-1));
  std::vector<Match> out;
  for (int i = 0; i < k; ++i) {
    if (idx[i] < 0) continue;
    out.push_back({&index_->scaled[static_cast<std::size_t>(idx[i])], std::sqrt(dist[i])});
  }
  return out;
}

}  // namespace sortcell::global
