// Meshes made in code: the carambola, non-fruit distractors, containers, the table and a
// checkerboard. Each is built in its own frame with the origin at the centre of its
// bottom face (z up), so a pose with z = 0 stands it on the table. Colours are RGB 0..1.
#pragma once

#include <Eigen/Core>

#include "sortcell/render/mesh.hpp"

namespace sortcell::render {

Mesh make_box(const Eigen::Vector3f& size, const Eigen::Vector3f& colour);
// A closed cylinder (axis z) with `segments` sides.
Mesh make_cylinder(float radius, float height, const Eigen::Vector3f& colour, int segments = 32);
// An open-topped mug: outer and inner wall, a floor, a rim and a handle on +x.
Mesh make_mug(float radius, float height, const Eigen::Vector3f& colour);
// An open box (a basket, a bin, a tray): floor and four walls of the given thickness.
Mesh make_open_box(const Eigen::Vector3f& size, float wall, const Eigen::Vector3f& colour);
// A carambola lying on its side: a five-ridged star-shaped prism along x whose section
// shrinks towards both ends; `radius` is the ridge radius, valleys are at 60 % of it.
Mesh make_carambola(float length, float radius, const Eigen::Vector3f& colour);
// The table top: a tiled plane z = 0 over [min, max] with a faint wood-like grain.
Mesh make_table(const Eigen::Vector2f& min, const Eigen::Vector2f& max,
                const Eigen::Vector3f& colour, float tile = 0.05f);
// A checkerboard of rows x cols squares in the plane z = 0, its origin at the board's
// centre; the first square (min x, min y) is black. A white margin of one square
// surrounds the pattern (as on a printed board).
Mesh make_checkerboard(int rows, int cols, float square);

}  // namespace sortcell::render
