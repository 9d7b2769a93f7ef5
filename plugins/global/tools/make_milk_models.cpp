// Writes the milk-carton model library of configs/milk_scene.yaml from PCL's real
// scene (shared data): the carton cut-out (milk_color.pcd, true pose identity) and
// the tutorial model (true pose in gt_tutorial_milk_to_test_scene.txt), each moved
// into a z-up model frame (z = the scene's table normal, origin on the table below
// the carton) since the global recogniser describes models standing on a table.
// model.yaml keeps `scene_pose`: the model frame in the scene's camera frame.
//
//   global_make_milk_models SHARED_DATA/pcl OUT_DIR
#include <fstream>
#include <iostream>
#include <sstream>

#include "sortcell/perception/preprocess.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/model_library.hpp"

namespace pp = sortcell::perception;

namespace {

Eigen::Isometry3d read_pose(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<double> v;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double x;
    while (s >> x) v.push_back(x);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (v.size() == 16)
    for (int i = 0; i < 16; ++i) T.matrix()(i / 4, i % 4) = v[i];
  return T;
}

int write(const std::string& id, const sortcell::Cloud& scene_points, const Eigen::Isometry3d& M,
          const std::filesystem::path& out, const std::string& source) {
  auto cloud = std::make_shared<sortcell::Cloud>();
  const Eigen::Isometry3d inv = M.inverse();
  for (auto p : scene_points) {
    p.getVector3fMap() = (inv * p.getVector3fMap().cast<double>()).cast<float>();
    p.a = 255;
    cloud->push_back(p);
  }
  sortcell::scene::ObjectModel m;
  m.id = id, m.category = "object", m.name = "milk", m.colour = "white", m.shape = "box";
  m.symmetric = false;
  m.cloud = cloud;
  const auto [extents, centre] = sortcell::scene::bounding_box(*cloud);
  m.extents = extents, m.box_centre = centre;
  YAML::Node extra;
  std::vector<double> pose;
  for (int i = 0; i < 16; ++i) pose.push_back(M.matrix()(i / 4, i % 4));
  extra["scene_pose"] = pose;
  extra["source"] = source;
  m.extra = extra;
  auto status = sortcell::scene::write_model(m, out / id);
  if (!status) {
    std::cerr << status.message() << '\n';
    return 1;
  }
  std::cout << id << ": " << cloud->size() << " points, extents " << extents.transpose() << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: global_make_milk_models SHARED_DATA/pcl OUT_DIR\n";
    return 1;
  }
  const std::filesystem::path data = argv[1], out = argv[2];
  auto scene = sortcell::scene::load_cloud(data / "milk_cartoon_all_small_clorox.pcd");
  auto cut = sortcell::scene::load_cloud(data / "milk_color.pcd");
  auto tutorial =
      sortcell::scene::load_cloud(data / "data_repo_tutorials/correspondence_grouping/milk.pcd");
  for (auto* r : {&scene, &cut, &tutorial})
    if (!*r) {
      std::cerr << r->message() << '\n';
      return 1;
    }
  pp::PlaneOptions options;
  options.max_tilt_deg = 0;  // any orientation: the camera frame has no "up"
  auto plane = pp::fit_plane(**scene, pp::finite_points(**scene), options);
  if (!plane) {
    std::cerr << plane.message() << '\n';
    return 1;
  }
  Eigen::Vector3d up = plane->coefficients.head<3>();
  double d = plane->coefficients[3];
  if (d < 0) up = -up, d = -d;  // the camera (origin) lies above the table
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : **cut) centroid += p.getVector3fMap().cast<double>();
  centroid /= static_cast<double>((*cut)->size());
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(up) * up;
  x.normalize();
  M.linear() << x, up.cross(x), up;
  M.translation() = centroid - (up.dot(centroid) + d) * up;  // on the table below the carton
  std::cout << "table normal " << up.transpose() << ", offset " << d << '\n';

  sortcell::Cloud tutorial_in_scene;
  const Eigen::Isometry3d G = read_pose(data / "gt_tutorial_milk_to_test_scene.txt");
  for (auto p : **tutorial) {
    p.getVector3fMap() = (G * p.getVector3fMap().cast<double>()).cast<float>();
    tutorial_in_scene.push_back(p);
  }
  int rc = write("milk_color", **cut, M, out, "PCL test/milk_color.pcd (pose identity)");
  rc |= write("milk_tutorial", tutorial_in_scene, M, out,
              "PCL data tutorials/correspondence_grouping/milk.pcd moved by "
              "gt_tutorial_milk_to_test_scene.txt");
  return rc;
}
