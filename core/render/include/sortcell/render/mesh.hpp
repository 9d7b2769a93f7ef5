// Triangle meshes with optional texture, the renderer's input.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "sortcell/result.hpp"

namespace sortcell::render {

// An 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3

  // Bilinear lookup at texture coordinates (s, t), t = 0 at the bottom row (PLY convention).
  Eigen::Vector3f sample(float s, float t) const;
};

Result<Image> read_png(const std::filesystem::path& file);
Status write_png(const std::filesystem::path& file, const Image& image);
// Box-filtered copy whose longer side is at most `max_side` pixels.
Image downscale(const Image& image, int max_side);

struct Mesh {
  std::vector<Eigen::Vector3f> positions;  // metres, model frame
  std::vector<Eigen::Vector3f> normals;    // per vertex, unit; empty = computed on demand
  std::vector<Eigen::Vector2f> uv;         // per vertex (s, t); empty = untextured
  std::vector<Eigen::Vector3f> colours;    // per vertex RGB in 0..1; used where there is no texture
  std::vector<Eigen::Vector3i> faces;      // counter-clockwise seen from outside
  std::shared_ptr<const Image> texture;

  Eigen::AlignedBox3f bounds() const;
  // Area-weighted vertex normals from the faces.
  void compute_normals();
  // Appends another mesh (its texture is dropped: the result keeps vertex colours).
  void append(const Mesh& other, const Eigen::Affine3f& transform = Eigen::Affine3f::Identity());
  // Fills `colours` from the texture at each vertex's uv (keeps existing colours if untextured).
  void bake_vertex_colours();
};

// PLY, ascii or binary little-endian: vertex x y z [nx ny nz] [s t | u v | texture_u texture_v]
// [red green blue], faces as vertex index lists (polygons are fanned into triangles).
Result<Mesh> read_ply(const std::filesystem::path& file);
// Ascii PLY with x y z s t (when textured) red green blue and triangle faces.
Status write_ply(const std::filesystem::path& file, const Mesh& mesh);

}  // namespace sortcell::render
