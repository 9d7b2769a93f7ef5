// Writes the bundled fruit model library (configs/models/fruit) from the
// bundled meshes: points sampled evenly over each mesh's surface (area-weighted,
// fixed seed), coloured from its texture, in the model's own frame.
// Usage: sortcell_make_fruit_models OUT_DIR
#include <cstdio>
#include <random>
#include <set>

#include "sortcell/render/catalogue.hpp"
#include "sortcell/scene/model_library.hpp"

using namespace sortcell;

namespace {

constexpr int kPoints = 6000;

Cloud::Ptr sample_surface(render::Mesh mesh, std::uint64_t seed) {
  mesh.bake_vertex_colours();
  std::vector<double> area;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3f a = mesh.positions[f[0]], b = mesh.positions[f[1]], c = mesh.positions[f[2]];
    area.push_back(0.5 * (b - a).cross(c - a).norm());
  }
  std::mt19937_64 rng(seed);
  std::discrete_distribution<std::size_t> pick(area.begin(), area.end());
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  auto cloud = std::make_shared<Cloud>();
  for (int i = 0; i < kPoints; ++i) {
    const auto& f = mesh.faces[pick(rng)];
    float u = unit(rng), v = unit(rng);
    if (u + v > 1.f) u = 1.f - u, v = 1.f - v;
    const float w = 1.f - u - v;
    pcl::PointXYZRGBA p;
    p.getVector3fMap() = w * mesh.positions[f[0]] + u * mesh.positions[f[1]] + v * mesh.positions[f[2]];
    Eigen::Vector3f rgb = mesh.colours.empty()
                              ? Eigen::Vector3f(0.5f, 0.5f, 0.5f)
                              : Eigen::Vector3f(w * mesh.colours[f[0]] + u * mesh.colours[f[1]] + v * mesh.colours[f[2]]);
    rgb = (rgb * 255.f).cwiseMax(0.f).cwiseMin(255.f);
    p.r = static_cast<std::uint8_t>(rgb[0]);
    p.g = static_cast<std::uint8_t>(rgb[1]);
    p.b = static_cast<std::uint8_t>(rgb[2]);
    p.a = 255;
    cloud->push_back(p);
  }
  return cloud;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 1;
  }
  auto catalogue = render::ModelCatalogue::open_default();
  if (!catalogue) {
    std::fprintf(stderr, "%s\n", catalogue.message().c_str());
    return 2;
  }
  // Banana and pear have a direction worth estimating; the others are treated
  // as symmetric about their vertical axis.
  const std::set<std::string> asymmetric = {"banana", "pear"};
  // The fruit the paper sorts in two sizes (the renderer's big and small scales).
  const std::set<std::string> sized = {"apple", "carambola"};
  std::uint64_t seed = 1;
  for (const auto& id : (*catalogue)->fruit()) {
    const render::ModelInfo* info = (*catalogue)->info(id);
    auto mesh = (*catalogue)->mesh(id);
    if (!info || !mesh) {
      std::fprintf(stderr, "%s: %s\n", id.c_str(), mesh ? "no model info" : mesh.message().c_str());
      return 2;
    }
    scene::ObjectModel model;
    model.id = id;
    model.category = info->category;
    model.name = info->name;
    model.colour = info->colour;
    model.shape = info->shape;
    model.symmetric = !asymmetric.count(info->name);
    model.cloud = sample_surface(**mesh, seed++);
    std::tie(model.extents, model.box_centre) = scene::bounding_box(*model.cloud);
    if (sized.count(info->name)) {
      const double largest = model.extents.maxCoeff();
      const double mid_small = 0.5 * (render::kSmallScale + 1.0), mid_big = 0.5 * (render::kBigScale + 1.0);
      model.size_classes = {{"small", 0.0, largest * mid_small}, {"big", largest * mid_big, 10.0}};
    }
    const auto dir = std::filesystem::path(argv[1]) / id;
    if (auto s = scene::write_model(model, dir); !s) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 2;
    }
    std::printf("%s: %s %s, %.1f x %.1f x %.1f mm\n", dir.c_str(), model.colour.c_str(),
                model.name.c_str(), 1000 * model.extents.x(), 1000 * model.extents.y(),
                1000 * model.extents.z());
  }
  return 0;
}
