#include "sortcell/render/procedural.hpp"

#include <cmath>
#include <numbers>

namespace sortcell::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Adds a quad a-b-c-d (counter-clockwise seen from outside) with its own four vertices,
// so it is shaded flat.
void add_quad(Mesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
              const Eigen::Vector3f& d, const Eigen::Vector3f& colour) {
  const int base = static_cast<int>(m.positions.size());
  const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
  for (const auto* p : {&a, &b, &c, &d}) {
    m.positions.push_back(*p);
    m.normals.push_back(n);
    m.colours.push_back(colour);
  }
  m.faces.emplace_back(base, base + 1, base + 2);
  m.faces.emplace_back(base, base + 2, base + 3);
}

// An axis-aligned box from lo to hi.
void add_box(Mesh& m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
             const Eigen::Vector3f& colour) {
  auto p = [&](int i, int j, int k) {
    return Eigen::Vector3f(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z());
  };
  add_quad(m, p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0), colour);  // bottom
  add_quad(m, p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1), colour);  // top
  add_quad(m, p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1), colour);  // -y
  add_quad(m, p(1, 1, 0), p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), colour);  // +y
  add_quad(m, p(0, 1, 0), p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), colour);  // -x
  add_quad(m, p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1), colour);  // +x
}

// A ring strip between two circles (smooth normals from `outward` sign).
void add_tube(Mesh& m, float radius, float z0, float z1, int segments, bool outward,
              const Eigen::Vector3f& colour) {
  const int base = static_cast<int>(m.positions.size());
  for (int i = 0; i <= segments; ++i) {
    const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(segments);
    const Eigen::Vector3f dir(std::cos(a), std::sin(a), 0);
    for (float z : {z0, z1}) {
      m.positions.push_back(radius * dir + Eigen::Vector3f(0, 0, z));
      m.normals.push_back(outward ? dir : Eigen::Vector3f(-dir));
      m.colours.push_back(colour);
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int a = base + 2 * i, b = a + 2;
    if (outward) {
      m.faces.emplace_back(a, b, b + 1);
      m.faces.emplace_back(a, b + 1, a + 1);
    } else {
      m.faces.emplace_back(a, b + 1, b);
      m.faces.emplace_back(a, a + 1, b + 1);
    }
  }
}

// A flat annulus (or disc when inner == 0) at height z, facing up or down.
void add_annulus(Mesh& m, float inner, float outer, float z, int segments, bool up,
                 const Eigen::Vector3f& colour) {
  const int base = static_cast<int>(m.positions.size());
  const Eigen::Vector3f n(0, 0, up ? 1.0f : -1.0f);
  for (int i = 0; i <= segments; ++i) {
    const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(segments);
    for (float r : {inner, outer}) {
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), z);
      m.normals.push_back(n);
      m.colours.push_back(colour);
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int a = base + 2 * i, b = a + 2;
    if (up) {
      m.faces.emplace_back(a, a + 1, b + 1);
      m.faces.emplace_back(a, b + 1, b);
    } else {
      m.faces.emplace_back(a, b + 1, a + 1);
      m.faces.emplace_back(a, b, b + 1);
    }
  }
}

}  // namespace

Mesh make_box(const Eigen::Vector3f& size, const Eigen::Vector3f& colour) {
  Mesh m;
  add_box(m, Eigen::Vector3f(-size.x() / 2, -size.y() / 2, 0),
          Eigen::Vector3f(size.x() / 2, size.y() / 2, size.z()), colour);
  return m;
}

Mesh make_cylinder(float radius, float height, const Eigen::Vector3f& colour, int segments) {
  Mesh m;
  add_tube(m, radius, 0, height, segments, true, colour);
  add_annulus(m, 0, radius, height, segments, true, colour);
  add_annulus(m, 0, radius, 0, segments, false, colour);
  return m;
}

Mesh make_mug(float radius, float height, const Eigen::Vector3f& colour) {
  Mesh m;
  const int segments = 32;
  const float wall = 0.004f, floor = 0.008f;
  add_tube(m, radius, 0, height, segments, true, colour);
  add_tube(m, radius - wall, floor, height, segments, false, colour);
  add_annulus(m, radius - wall, radius, height, segments, true, colour);
  add_annulus(m, 0, radius - wall, floor, segments, true, colour);
  add_annulus(m, 0, radius, 0, segments, false, colour);
  // The handle: a bar outside the wall and two arms joining it.
  const float t = 0.008f, reach = 0.025f;
  add_box(m, {radius + reach - t, -t / 2, 0.2f * height}, {radius + reach, t / 2, 0.8f * height},
          colour);
  add_box(m, {radius - wall, -t / 2, 0.8f * height - t}, {radius + reach, t / 2, 0.8f * height},
          colour);
  add_box(m, {radius - wall, -t / 2, 0.2f * height}, {radius + reach, t / 2, 0.2f * height + t},
          colour);
  return m;
}

Mesh make_open_box(const Eigen::Vector3f& size, float wall, const Eigen::Vector3f& colour) {
  Mesh m;
  const float hx = size.x() / 2, hy = size.y() / 2, h = size.z();
  add_box(m, {-hx, -hy, 0}, {hx, hy, wall}, colour);
  add_box(m, {-hx, -hy, 0}, {-hx + wall, hy, h}, colour);
  add_box(m, {hx - wall, -hy, 0}, {hx, hy, h}, colour);
  add_box(m, {-hx + wall, -hy, 0}, {hx - wall, -hy + wall, h}, colour);
  add_box(m, {-hx + wall, hy - wall, 0}, {hx - wall, hy, h}, colour);
  return m;
}

Mesh make_carambola(float length, float radius, const Eigen::Vector3f& colour) {
  Mesh m;
  const int rings = 24, around = 40;  // 40 = 5 ridges x 8 steps
  // Section outline: ridges at radius, valleys at 0.6 radius, rounded between.
  auto outline = [&](float a) {
    const float ridge = 0.5f + 0.5f * std::cos(5 * a);
    return radius * (0.6f + 0.4f * std::pow(ridge, 1.5f));
  };
  // Section scale along the axis: a rounded spindle, slightly blunt at the ends.
  auto taper = [&](float x) {
    const float u = 2 * x / length;
    return std::pow(std::max(0.0f, 1 - u * u), 0.45f);
  };
  for (int i = 0; i <= rings; ++i) {
    const float x = -length / 2 + length * static_cast<float>(i) / rings;
    const float s = std::max(taper(x), 0.02f);
    for (int j = 0; j < around; ++j) {
      // One ridge points straight up, so the fruit rests on two ridges.
      const float a = 2 * kPi * static_cast<float>(j) / around + kPi / 10;
      const float r = outline(a - kPi / 10) * s;
      m.positions.emplace_back(x, r * std::cos(a), r * std::sin(a));
      // Valleys slightly darker than the ridges.
      const float ridge = 0.5f + 0.5f * std::cos(5 * (a - kPi / 10));
      m.colours.push_back((colour * (0.85f + 0.15f * ridge)).cwiseMin(1.0f));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < around; ++j) {
      const int a = i * around + j, b = i * around + (j + 1) % around;
      m.faces.emplace_back(a, a + around, b + around);
      m.faces.emplace_back(a, b + around, b);
    }
  }
  // Orientation check: faces must point outwards (the ring order above is one convention).
  m.compute_normals();
  const Eigen::Vector3f p = m.positions[around * rings / 2];
  if (m.normals[around * rings / 2].dot(Eigen::Vector3f(0, p.y(), p.z())) < 0) {
    for (auto& f : m.faces) std::swap(f[1], f[2]);
    m.compute_normals();
  }
  const float lift = -m.bounds().min().z();
  for (auto& q : m.positions) q.z() += lift;
  return m;
}

Mesh make_table(const Eigen::Vector2f& min, const Eigen::Vector2f& max,
                const Eigen::Vector3f& colour, float tile) {
  Mesh m;
  const int nx = std::max(1, static_cast<int>(std::ceil((max.x() - min.x()) / tile)));
  const int ny = std::max(1, static_cast<int>(std::ceil((max.y() - min.y()) / tile)));
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const float x = min.x() + (max.x() - min.x()) * static_cast<float>(i) / nx;
      const float y = min.y() + (max.y() - min.y()) * static_cast<float>(j) / ny;
      m.positions.emplace_back(x, y, 0.0f);
      m.normals.emplace_back(0.0f, 0.0f, 1.0f);
      const float grain = 0.04f * std::sin(37.0f * y + 3.0f * std::sin(11.0f * x));
      m.colours.push_back((colour * (1.0f + grain)).cwiseMin(1.0f));
    }
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const int a = i * (ny + 1) + j, b = a + ny + 1;
      m.faces.emplace_back(a, b, b + 1);
      m.faces.emplace_back(a, b + 1, a + 1);
    }
  }
  return m;
}

Mesh make_checkerboard(int rows, int cols, float square) {
  Mesh m;
  const Eigen::Vector3f black(0.05f, 0.05f, 0.05f), white(0.92f, 0.92f, 0.92f);
  const float x0 = -cols * square / 2, y0 = -rows * square / 2;
  for (int r = -1; r <= rows; ++r) {
    for (int c = -1; c <= cols; ++c) {
      const bool margin = r < 0 || c < 0 || r == rows || c == cols;
      const Eigen::Vector3f& colour = !margin && (r + c) % 2 == 0 ? black : white;
      const float x = x0 + c * square, y = y0 + r * square;
      add_quad(m, {x, y, 0}, {x + square, y, 0}, {x + square, y + square, 0}, {x, y + square, 0},
               colour);
    }
  }
  return m;
}

}  // namespace sortcell::render
