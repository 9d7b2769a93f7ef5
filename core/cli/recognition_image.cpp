#include "recognition_image.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>

namespace sortcell::cli {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

// A 5x7 font, column-major, bit 0 at the top: digits, A-Z, '-', '.' and '_'.
const char* const kGlyphChars = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ-._";
constexpr std::uint8_t kGlyphs[][5] = {
    {0x3E, 0x51, 0x49, 0x45, 0x3E}, {0x00, 0x42, 0x7F, 0x40, 0x00}, {0x42, 0x61, 0x51, 0x49, 0x46},
    {0x21, 0x41, 0x45, 0x4B, 0x31}, {0x18, 0x14, 0x12, 0x7F, 0x10}, {0x27, 0x45, 0x45, 0x45, 0x39},
    {0x3C, 0x4A, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03}, {0x36, 0x49, 0x49, 0x49, 0x36},
    {0x06, 0x49, 0x49, 0x29, 0x1E}, {0x7C, 0x12, 0x11, 0x12, 0x7C}, {0x7F, 0x49, 0x49, 0x49, 0x36},
    {0x3E, 0x41, 0x41, 0x41, 0x22}, {0x7F, 0x41, 0x41, 0x22, 0x1C}, {0x7F, 0x49, 0x49, 0x49, 0x41},
    {0x7F, 0x09, 0x09, 0x09, 0x01}, {0x3E, 0x41, 0x49, 0x49, 0x7A}, {0x7F, 0x08, 0x08, 0x08, 0x7F},
    {0x00, 0x41, 0x7F, 0x41, 0x00}, {0x20, 0x40, 0x41, 0x3F, 0x01}, {0x7F, 0x08, 0x14, 0x22, 0x41},
    {0x7F, 0x40, 0x40, 0x40, 0x40}, {0x7F, 0x02, 0x1C, 0x02, 0x7F}, {0x7F, 0x04, 0x08, 0x10, 0x7F},
    {0x3E, 0x41, 0x41, 0x41, 0x3E}, {0x7F, 0x09, 0x09, 0x09, 0x06}, {0x3E, 0x41, 0x51, 0x21, 0x5E},
    {0x7F, 0x09, 0x19, 0x29, 0x46}, {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7F, 0x01, 0x01},
    {0x3F, 0x40, 0x40, 0x40, 0x3F}, {0x1F, 0x20, 0x40, 0x20, 0x1F}, {0x3F, 0x40, 0x38, 0x40, 0x3F},
    {0x63, 0x14, 0x08, 0x14, 0x63}, {0x07, 0x08, 0x70, 0x08, 0x07}, {0x61, 0x51, 0x49, 0x45, 0x43},
    {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00}, {0x40, 0x40, 0x40, 0x40, 0x40}};

void put(render::Image& image, int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  auto* px = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
  px[0] = c[0], px[1] = c[1], px[2] = c[2];
}

void line(render::Image& image, Eigen::Vector2d a, Eigen::Vector2d b, const Rgb& c) {
  const int steps = static_cast<int>(std::ceil((b - a).lpNorm<Eigen::Infinity>()));
  if (steps > 4 * (image.width + image.height)) return;  // a wild projection: skip it
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = steps == 0 ? a : a + (b - a) * (static_cast<double>(i) / steps);
    put(image, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), c);
  }
}

// Text at scale 2 on a dark plate, its top-left corner at (x, y).
void text(render::Image& image, int x, int y, const std::string& s, const Rgb& c) {
  const int w = static_cast<int>(s.size()) * 12 + 2;
  for (int dy = -1; dy < 15; ++dy)
    for (int dx = -1; dx < w; ++dx) put(image, x + dx, y + dy, {20, 20, 20});
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char* g = std::strchr(kGlyphChars, std::toupper(static_cast<unsigned char>(s[i])));
    if (s[i] == ' ' || g == nullptr || *g == '\0') continue;
    const auto& glyph = kGlyphs[g - kGlyphChars];
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 7; ++row)
        if (glyph[col] & (1 << row))
          for (int k = 0; k < 4; ++k)
            put(image, x + static_cast<int>(i) * 12 + col * 2 + k % 2, y + row * 2 + k / 2, c);
  }
}

}  // namespace

void draw_recognition(render::Image& image, const Camera& camera, const SemanticMap& map) {
  const auto& in = camera.intrinsics;
  const Eigen::Isometry3d T_camera_robot = camera.T_robot_camera.inverse();
  const auto project = [&](const Eigen::Vector3d& robot) -> std::optional<Eigen::Vector2d> {
    const Eigen::Vector3d c = T_camera_robot * robot;
    if (c.z() <= 1e-3) return std::nullopt;
    return Eigen::Vector2d(in.fx * c.x() / c.z() + in.cx, in.fy * c.y() / c.z() + in.cy);
  };
  for (const auto& o : map.objects) {
    if (o.category == "container") continue;
    const bool known = o.name != "unknown";
    const Rgb box_colour = known ? Rgb{40, 255, 40} : Rgb{255, 40, 40};
    const Eigen::Vector3d half = o.extents / 2;
    std::array<std::optional<Eigen::Vector2d>, 8> corners;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d sign((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
      corners[i] = project(o.pose * half.cwiseProduct(sign));
    }
    for (int i = 0; i < 8; ++i)
      for (int bit : {1, 2, 4})
        if ((i & bit) == 0 && corners[i] && corners[i | bit])
          line(image, *corners[i], *corners[i | bit], box_colour);
    const auto centre = project(o.pose.translation());
    if (!centre) continue;
    const double axis = std::max(0.03, 0.6 * o.extents.maxCoeff());
    const Rgb axis_colour[3] = {{255, 0, 0}, {0, 255, 0}, {0, 80, 255}};
    for (int k = 0; k < 3; ++k)
      if (auto tip = project(o.pose * (axis * Eigen::Vector3d::Unit(k))))
        line(image, *centre, *tip, axis_colour[k]);
    double top = centre->y();
    for (const auto& c : corners)
      if (c) top = std::min(top, c->y());
    std::string label = o.name;
    if (!o.colour.empty() && known) label = o.colour + " " + label;
    text(image, static_cast<int>(centre->x()) - static_cast<int>(label.size()) * 6,
         static_cast<int>(top) - 18, label, box_colour);
  }
}

}  // namespace sortcell::cli
