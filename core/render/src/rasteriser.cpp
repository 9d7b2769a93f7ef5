#include "sortcell/render/rasteriser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace sortcell::render {

// ----- random numbers -----

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNear = 0.05f;  // m: triangles reaching nearer than this are not drawn
}  // namespace

Random::Random(std::uint64_t seed) {
  std::mt19937_64 engine(seed);  // its output sequence is fixed by the standard
  for (auto& s : state_) s = engine();
}

// xoshiro256** seeded from mt19937_64: fast and stable.
std::uint64_t Random::next() {
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

double Random::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Random::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
int Random::integer(int lo, int hi) {
  const auto span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(next() % span);
}
double Random::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

// ----- camera -----

Camera look_at_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      const CameraIntrinsics& intrinsics) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY();  // looking straight down or up
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Camera camera;
  camera.intrinsics = intrinsics;
  camera.T_robot_camera.linear().col(0) = x;
  camera.T_robot_camera.linear().col(1) = y;
  camera.T_robot_camera.linear().col(2) = z;
  camera.T_robot_camera.translation() = eye;
  return camera;
}

// ----- rasterisation -----

namespace {

struct Fragment {
  float z = kInf;
  int instance = -1;
  int face = -1;
  float b0 = 0, b1 = 0;  // perspective-correct barycentrics of vertices 1 and 2 (0 = rest)
};

// Faces whose texture coordinates jump across the atlas (scans store one (s, t) per
// vertex, so faces on a seam interpolate through unrelated texels): coloured from their
// vertex colours instead. A face is on a seam when its texture-space size per metre is
// far above the mesh's median.
std::vector<bool> seam_faces(const Mesh& mesh) {
  std::vector<bool> seam(mesh.faces.size(), false);
  if (!mesh.texture || mesh.uv.size() != mesh.positions.size()) return seam;
  std::vector<float> ratio(mesh.faces.size());
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    float uv_len = 0, len = 0;
    for (int k = 0; k < 3; ++k) {
      uv_len = std::max(uv_len, (mesh.uv[f[k]] - mesh.uv[f[(k + 1) % 3]]).norm());
      len = std::max(len, (mesh.positions[f[k]] - mesh.positions[f[(k + 1) % 3]]).norm());
    }
    ratio[i] = len > 0 ? uv_len / len : 0;
  }
  std::vector<float> sorted = ratio;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const float limit = 3.0f * sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < ratio.size(); ++i) seam[i] = ratio[i] > limit;
  return seam;
}

struct Prepared {
  std::vector<Eigen::Vector3f> cam;  // vertices in the camera frame
  std::vector<bool> seam;
  Eigen::Matrix3f rotation;  // model -> robot, for normals
};

void rasterise(const Prepared& p, const Mesh& mesh, int instance, const CameraIntrinsics& k,
               std::vector<Fragment>& frags) {
  const int w = k.width, h = k.height;
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const auto& f = mesh.faces[fi];
    const Eigen::Vector3f& a = p.cam[f[0]];
    const Eigen::Vector3f& b = p.cam[f[1]];
    const Eigen::Vector3f& c = p.cam[f[2]];
    if (a.z() < kNear || b.z() < kNear || c.z() < kNear) continue;
    const float ax = static_cast<float>(k.fx * a.x() / a.z() + k.cx);
    const float ay = static_cast<float>(k.fy * a.y() / a.z() + k.cy);
    const float bx = static_cast<float>(k.fx * b.x() / b.z() + k.cx);
    const float by = static_cast<float>(k.fy * b.y() / b.z() + k.cy);
    const float cx = static_cast<float>(k.fx * c.x() / c.z() + k.cx);
    const float cy = static_cast<float>(k.fy * c.y() / c.z() + k.cy);
    const float area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({ax, bx, cx}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({ax, bx, cx}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({ay, by, cy}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({ay, by, cy}))));
    const float inv_area = 1.0f / area;
    const float iza = 1.0f / a.z(), izb = 1.0f / b.z(), izc = 1.0f / c.z();
    for (int y = y0; y <= y1; ++y) {
      const auto py = static_cast<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const auto px = static_cast<float>(x);
        // Screen-space barycentrics; pixel centres sit at integer coordinates.
        const float w0 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) * inv_area;
        const float w1 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) * inv_area;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float inv_z = w0 * iza + w1 * izb + w2 * izc;
        const float z = 1.0f / inv_z;
        Fragment& frag = frags[static_cast<std::size_t>(y) * w + x];
        if (z >= frag.z) continue;
        frag = {z, instance, static_cast<int>(fi), w1 * izb * z, w2 * izc * z};
      }
    }
  }
}

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

}  // namespace

Rendering render(const std::vector<Instance>& scene, const Camera& camera,
                 const RenderOptions& options) {
  const CameraIntrinsics& k = camera.intrinsics;
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const Eigen::Isometry3d camera_from_robot = camera.T_robot_camera.inverse();

  std::vector<Prepared> prepared(scene.size());
  std::vector<Fragment> frags(n);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const Mesh& mesh = *scene[i].mesh;
    Prepared& p = prepared[i];
    const Eigen::Affine3d to_camera =
        camera_from_robot * scene[i].pose * Eigen::Scaling(scene[i].scale);
    const Eigen::Affine3f m = to_camera.cast<float>();
    p.cam.reserve(mesh.positions.size());
    for (const auto& v : mesh.positions) p.cam.push_back(m * v);
    p.seam = seam_faces(mesh);
    p.rotation = scene[i].pose.linear().cast<float>();
    rasterise(p, mesh, static_cast<int>(i), k, frags);
  }

  // Shading: Lambert + ambient with interpolated vertex normals, two-sided.
  std::vector<Eigen::Vector3f> colour(n, Eigen::Vector3f::Zero());
  const Eigen::Vector3f light = options.lighting.towards_light.normalized().cast<float>();
  const Eigen::Matrix3f robot_from_camera = camera.T_robot_camera.linear().cast<float>();
  for (std::size_t i = 0; i < n; ++i) {
    const Fragment& fr = frags[i];
    if (fr.instance < 0) continue;
    const Mesh& mesh = *scene[fr.instance].mesh;
    const Prepared& p = prepared[fr.instance];
    const auto& f = mesh.faces[fr.face];
    const float b0 = 1.0f - fr.b0 - fr.b1, b1 = fr.b0, b2 = fr.b1;
    Eigen::Vector3f albedo;
    if (mesh.texture && !p.seam[fr.face]) {
      const Eigen::Vector2f uv = b0 * mesh.uv[f[0]] + b1 * mesh.uv[f[1]] + b2 * mesh.uv[f[2]];
      albedo = mesh.texture->sample(uv.x(), uv.y());
    } else if (mesh.colours.size() == mesh.positions.size()) {
      albedo = b0 * mesh.colours[f[0]] + b1 * mesh.colours[f[1]] + b2 * mesh.colours[f[2]];
    } else {
      albedo = Eigen::Vector3f::Constant(0.6f);
    }
    Eigen::Vector3f normal;
    if (mesh.normals.size() == mesh.positions.size()) {
      normal = b0 * mesh.normals[f[0]] + b1 * mesh.normals[f[1]] + b2 * mesh.normals[f[2]];
    } else {
      normal = (mesh.positions[f[1]] - mesh.positions[f[0]])
                   .cross(mesh.positions[f[2]] - mesh.positions[f[0]]);
    }
    normal = (p.rotation * normal).normalized();
    // Two-sided: a normal facing away from the viewing ray is turned round.
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    const Eigen::Vector3f ray(static_cast<float>((u - k.cx) / k.fx),
                              static_cast<float>((v - k.cy) / k.fy), 1.0f);
    if (normal.dot(robot_from_camera * ray) > 0) normal = -normal;
    const float lambert = std::max(0.0f, normal.dot(light));
    colour[i] =
        albedo * static_cast<float>(options.lighting.ambient + options.lighting.diffuse * lambert);
  }

  Rendering out;
  out.depth.resize(n);
  out.labels.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) out.depth[i] = frags[i].z;
  auto cloud = std::make_shared<Cloud>();
  cloud->width = static_cast<std::uint32_t>(w);
  cloud->height = static_cast<std::uint32_t>(h);
  cloud->is_dense = false;
  cloud->points.resize(n);

  const NoiseModel& nm = options.noise;
  Random rng(options.seed);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double fb = k.fx * nm.baseline;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      pcl::PointXYZRGBA& pt = cloud->points[i];
      pt.a = 255;
      std::size_t src = i;
      if (nm.enabled) {
        // Every pixel draws the same five numbers, so one pixel's outcome never shifts
        // the random stream of the next.
        const double ju = rng.normal(), jv = rng.normal(), jz = rng.normal(), drop = rng.uniform();
        const double jc[3] = {rng.normal(), rng.normal(), rng.normal()};
        const int su =
            std::clamp(u + static_cast<int>(std::lround(ju * nm.lateral_sigma)), 0, w - 1);
        const int sv =
            std::clamp(v + static_cast<int>(std::lround(jv * nm.lateral_sigma)), 0, h - 1);
        src = static_cast<std::size_t>(sv) * w + su;
        double z = frags[src].z;
        bool valid = std::isfinite(z);
        if (valid && drop < nm.edge_dropout) {
          // A depth discontinuity near the return.
          const int e = nm.edge_radius;
          for (int dv = -e; dv <= e && valid; ++dv) {
            for (int du = -e; du <= e && valid; ++du) {
              const int nu = su + du, nv = sv + dv;
              if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
              const float zn = frags[static_cast<std::size_t>(nv) * w + nu].z;
              if (!std::isfinite(zn) || std::abs(zn - z) > nm.edge_jump * z) valid = false;
            }
          }
        }
        if (valid) {
          const double sigma = nm.axial_a + nm.axial_b * (z - nm.axial_z0) * (z - nm.axial_z0);
          z += sigma * jz;
          const double d = std::round(fb / z / nm.disparity_step) * nm.disparity_step;
          z = d > 0 ? fb / d : std::numeric_limits<double>::infinity();
          valid = z >= nm.min_range && z <= nm.max_range;
        }
        if (!valid) {
          pt.x = pt.y = pt.z = nan;
          pt.r = pt.g = pt.b = 0;
          continue;
        }
        pt.x = static_cast<float>((u - k.cx) * z / k.fx);
        pt.y = static_cast<float>((v - k.cy) * z / k.fy);
        pt.z = static_cast<float>(z);
        const Eigen::Vector3f& c = colour[src];
        pt.r = to_byte(c.x() * 255.0 + nm.colour_sigma * jc[0]);
        pt.g = to_byte(c.y() * 255.0 + nm.colour_sigma * jc[1]);
        pt.b = to_byte(c.z() * 255.0 + nm.colour_sigma * jc[2]);
      } else {
        const double z = frags[i].z;
        if (!std::isfinite(z)) {
          pt.x = pt.y = pt.z = nan;
          pt.r = pt.g = pt.b = 0;
          continue;
        }
        pt.x = static_cast<float>((u - k.cx) * z / k.fx);
        pt.y = static_cast<float>((v - k.cy) * z / k.fy);
        pt.z = static_cast<float>(z);
        const Eigen::Vector3f& c = colour[i];
        pt.r = to_byte(c.x() * 255.0);
        pt.g = to_byte(c.y() * 255.0);
        pt.b = to_byte(c.z() * 255.0);
      }
      out.labels[i] = frags[src].instance >= 0 ? scene[frags[src].instance].label : -1;
    }
  }
  out.cloud = cloud;
  return out;
}

}  // namespace sortcell::render
