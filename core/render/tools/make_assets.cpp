// sortcell_make_assets SRC_DIR OUT_DIR [TRIANGLES] [TEXTURE_SIDE]
// Makes the bundled reduced copy of the YCB fruit: each SRC_DIR/<id>/nontextured.ply is
// decimated by VTK's quadric decimation (through PCL) to about TRIANGLES faces, every new
// vertex takes the texture coordinates of the nearest original vertex, vertex colours are
// baked from the full-size texture, and texture_map.png is box-filtered to TEXTURE_SIDE px.
#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>
#include <pcl/surface/vtk_smoothing/vtk_mesh_quadric_decimation.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>

#include "sortcell/render/mesh.hpp"

namespace fs = std::filesystem;
using sortcell::render::Mesh;

namespace {

Mesh decimate(const Mesh& in, int triangles) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& p : in.positions) cloud.push_back({p.x(), p.y(), p.z()});
  auto mesh = std::make_shared<pcl::PolygonMesh>();
  pcl::toPCLPointCloud2(cloud, mesh->cloud);
  for (const auto& f : in.faces) {
    pcl::Vertices v;
    v.vertices = {f[0], f[1], f[2]};
    mesh->polygons.push_back(v);
  }
  pcl::MeshQuadricDecimationVTK decimation;
  decimation.setInputMesh(mesh);
  decimation.setTargetReductionFactor(1.0f - static_cast<float>(triangles) /
                                                 static_cast<float>(in.faces.size()));
  pcl::PolygonMesh reduced;
  decimation.process(reduced);

  pcl::PointCloud<pcl::PointXYZ> points;
  pcl::fromPCLPointCloud2(reduced.cloud, points);
  Mesh out;
  out.texture = in.texture;
  for (const auto& p : points) {
    const Eigen::Vector3f q(p.x, p.y, p.z);
    out.positions.push_back(q);
    // The nearest original vertex lends its texture coordinates (the decimated
    // vertices lie on the original surface, within a fraction of a millimetre).
    std::size_t best = 0;
    float best_d = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < in.positions.size(); ++i) {
      const float d = (in.positions[i] - q).squaredNorm();
      if (d < best_d) best_d = d, best = i;
    }
    if (!in.uv.empty()) out.uv.push_back(in.uv[best]);
    if (!in.colours.empty()) out.colours.push_back(in.colours[best]);
  }
  for (const auto& poly : reduced.polygons) {
    for (std::size_t i = 2; i < poly.vertices.size(); ++i) {
      out.faces.emplace_back(static_cast<int>(poly.vertices[0]),
                             static_cast<int>(poly.vertices[i - 1]),
                             static_cast<int>(poly.vertices[i]));
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr
        << "usage: sortcell_make_assets SRC_DIR OUT_DIR [TRIANGLES=1500] [TEXTURE_SIDE=512]\n";
    return 1;
  }
  const fs::path src = argv[1], out = argv[2];
  const int triangles = argc > 3 ? std::stoi(argv[3]) : 1500;
  const int side = argc > 4 ? std::stoi(argv[4]) : 512;
  int made = 0;
  for (const auto& entry : fs::directory_iterator(src)) {
    const fs::path ply = entry.path() / "nontextured.ply";
    if (!fs::exists(ply)) continue;
    const std::string id = entry.path().filename().string();
    auto mesh = sortcell::render::read_ply(ply);
    if (!mesh) {
      std::cerr << mesh.message() << '\n';
      return 1;
    }
    const fs::path png = entry.path() / "texture_map.png";
    if (fs::exists(png)) {
      auto image = sortcell::render::read_png(png);
      if (!image) {
        std::cerr << image.message() << '\n';
        return 1;
      }
      mesh->texture = std::make_shared<sortcell::render::Image>(std::move(*image));
      mesh->bake_vertex_colours();
    } else {
      mesh->uv.clear();  // untextured scan: the renderer colours it from its catalogue entry
    }
    Mesh reduced = decimate(*mesh, triangles);
    fs::create_directories(out / id);
    if (auto s = sortcell::render::write_ply(out / id / "mesh.ply", reduced); !s) {
      std::cerr << s.message() << '\n';
      return 1;
    }
    if (mesh->texture) {
      auto small = sortcell::render::downscale(*mesh->texture, side);
      if (auto s = sortcell::render::write_png(out / id / "texture.png", small); !s) {
        std::cerr << s.message() << '\n';
        return 1;
      }
    }
    const auto box = reduced.bounds();
    std::printf("%s: %zu -> %zu triangles, %zu vertices, box %.4f x %.4f x %.4f m\n", id.c_str(),
                mesh->faces.size(), reduced.faces.size(), reduced.positions.size(), box.sizes().x(),
                box.sizes().y(), box.sizes().z());
    ++made;
  }
  if (made == 0) {
    std::cerr << src.string() << ": error: no <id>/nontextured.ply found\n";
    return 1;
  }
  return 0;
}
