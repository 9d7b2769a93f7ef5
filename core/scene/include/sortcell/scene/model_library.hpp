// Object models: what a recogniser looks for.
//
// A model is a folder holding
//   model.yaml   id, category, name, colour, shape, symmetric, size, size_classes, extras
//   cloud.pcd    XYZRGB (normals optional: normal_x normal_y normal_z), in the model frame
// e.g.
//   id: 013_apple
//   category: fruit
//   name: apple
//   colour: red
//   shape: sphere
//   symmetric: true
//   size: {length: 0.075, width: 0.074, height: 0.071}   # the model's own bounding box
//   box_centre: [0.0, 0.0, 0.035]                         # its centre, model frame
//   size_classes: {big: [0.072, 0.100], small: [0.050, 0.072]}  # on the largest extent
//   source: ...                                            # anything else is kept
//
// A library is a folder of model folders, with an optional `library.yaml`
// (`models: [folder, ...]`) that lists them in order; without it every sub-folder
// holding a model.yaml is a model, sorted by name.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <yaml-cpp/yaml.h>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::scene {

struct SizeClass {
  std::string name;        // big, small, ...
  double min = 0.0, max = 0.0;  // largest extent in metres, [min, max)
};

struct ObjectModel {
  std::string id, category, name, colour, shape;
  bool symmetric = false;             // rotation about the model's z axis is free
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();     // length, width, height (m)
  Eigen::Vector3d box_centre = Eigen::Vector3d::Zero();  // model frame
  std::vector<SizeClass> size_classes;
  Cloud::Ptr cloud;                                      // model frame
  pcl::PointCloud<pcl::Normal>::Ptr normals;             // null when cloud.pcd has none
  YAML::Node extra;                   // the other keys of model.yaml (a map)
  std::filesystem::path dir;

  // The size class whose range holds `largest_extent`, or "" when none does.
  std::string size_class_of(double largest_extent) const;
};

struct ModelLibrary {
  std::filesystem::path dir;
  std::vector<ObjectModel> models;

  const ObjectModel* find(const std::string& id) const;
};

// Errors name the model folder and, for model.yaml, line and column.
Result<ObjectModel> load_model(const std::filesystem::path& dir);
Result<ModelLibrary> load_model_library(const std::filesystem::path& dir);

// Writes model.yaml and cloud.pcd (binary, with normals when present) into `dir`,
// each atomically. Extents and box_centre are written as given.
Status write_model(const ObjectModel& model, const std::filesystem::path& dir);

// The axis-aligned bounding box of the finite points: {extents, centre}.
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const Cloud& cloud);

}  // namespace sortcell::scene
