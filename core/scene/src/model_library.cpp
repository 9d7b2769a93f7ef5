#include "sortcell/scene/model_library.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include "sortcell/scene/atomic_file.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "yaml_util.hpp"

namespace sortcell::scene {
namespace {

using detail::diag;

const char* const kKnownKeys[] = {"id",   "category",   "name",        "colour",      "shape",
                                  "symmetric", "size", "box_centre", "size_classes"};

bool known_key(const std::string& key) {
  return std::any_of(std::begin(kKnownKeys), std::end(kKnownKeys),
                     [&](const char* k) { return key == k; });
}

// Normals of cloud.pcd when it has normal_x/y/z, else null.
Result<pcl::PointCloud<pcl::Normal>::Ptr> load_normals(const std::filesystem::path& path,
                                                       std::size_t expected) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, type = 0;
  unsigned int index = 0;
  const auto previous = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  int rc = reader.readHeader(path.string(), blob, origin, orientation, version, type, index);
  bool has = false;
  for (const auto& f : blob.fields) has = has || f.name == "normal_x";
  if (rc >= 0 && has) rc = reader.read(path.string(), blob);
  pcl::console::setVerbosityLevel(previous);
  if (rc < 0) return make_error(Diagnostic{path.string(), 0, 0, "cannot read the normals"}.format());
  if (!has) return pcl::PointCloud<pcl::Normal>::Ptr();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::fromPCLPointCloud2(blob, *normals);
  if (normals->size() != expected) {
    return make_error(Diagnostic{path.string(), 0, 0, "normals and points differ in number"}.format());
  }
  return normals;
}

Result<std::vector<SizeClass>> parse_size_classes(const std::string& file, const YAML::Node& node) {
  if (!node.IsMap()) {
    return make_error(diag(file, node, "size_classes: expected a map like {big: [min, max]}"));
  }
  std::vector<SizeClass> out;
  for (const auto& kv : node) {
    auto range = detail::get_numbers(file, kv.second, "size_classes " + kv.first.Scalar());
    if (!range) return range.error();
    if (range->size() != 2 || (*range)[0] < 0 || (*range)[0] >= (*range)[1]) {
      return make_error(diag(file, kv.second, "size_classes " + kv.first.Scalar() +
                                                  ": expected [min, max] in metres, min < max"));
    }
    out.push_back({kv.first.Scalar(), (*range)[0], (*range)[1]});
  }
  return out;
}

Result<Eigen::Vector3d> parse_vector3(const std::string& file, const YAML::Node& node,
                                      const std::string& what) {
  auto v = detail::get_numbers(file, node, what);
  if (!v) return v.error();
  if (v->size() != 3) return make_error(diag(file, node, what + ": expected [x, y, z]"));
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

}  // namespace

std::string ObjectModel::size_class_of(double largest_extent) const {
  for (const auto& c : size_classes) {
    if (largest_extent >= c.min && largest_extent < c.max) return c.name;
  }
  return "";
}

const ObjectModel* ModelLibrary::find(const std::string& id) const {
  for (const auto& m : models) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const Cloud& cloud) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d v = p.getVector3fMap().cast<double>();
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (!(lo.array() <= hi.array()).all()) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  return {hi - lo, 0.5 * (hi + lo)};
}

Result<ObjectModel> load_model(const std::filesystem::path& dir) {
  const auto yaml_path = dir / "model.yaml";
  const std::string file = yaml_path.string();
  auto doc = detail::load_yaml_file(file);
  if (!doc) return doc.error();
  const YAML::Node& root = *doc;
  if (!root.IsMap()) return make_error(diag(file, root, "expected a map (id, category, name, ...)"));

  ObjectModel m;
  m.dir = dir;
  for (const char* key : {"id", "category", "name"}) {
    if (!root[key]) return make_error(diag(file, root, std::string("missing key '") + key + "'"));
  }
  for (auto [key, target] : {std::pair{"id", &m.id}, std::pair{"category", &m.category},
                             std::pair{"name", &m.name}, std::pair{"colour", &m.colour},
                             std::pair{"shape", &m.shape}}) {
    if (!root[key]) continue;
    auto s = detail::get_string(file, root[key], key);
    if (!s) return s.error();
    *target = *s;
  }
  if (m.id.empty()) return make_error(diag(file, root["id"], "id must not be empty"));
  if (root["symmetric"]) {
    auto b = detail::get_bool(file, root["symmetric"], "symmetric");
    if (!b) return b.error();
    m.symmetric = *b;
  }
  if (root["size_classes"]) {
    auto classes = parse_size_classes(file, root["size_classes"]);
    if (!classes) return classes.error();
    m.size_classes = std::move(*classes);
  }
  m.extra = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : root) {
    if (!known_key(kv.first.Scalar())) m.extra[kv.first.Scalar()] = kv.second;
  }

  auto cloud = load_cloud(dir / "cloud.pcd");
  if (!cloud) return cloud.error();
  m.cloud = std::move(*cloud);
  auto normals = load_normals(dir / "cloud.pcd", m.cloud->size());
  if (!normals) return normals.error();
  m.normals = std::move(*normals);

  const auto [extents, centre] = bounding_box(*m.cloud);
  m.extents = extents;
  m.box_centre = centre;
  if (const auto size = root["size"]) {
    if (!size.IsMap()) return make_error(diag(file, size, "size: expected {length, width, height}"));
    int axis = 0;
    for (const char* key : {"length", "width", "height"}) {
      if (!size[key]) return make_error(diag(file, size, std::string("size: missing '") + key + "'"));
      auto v = detail::get_number(file, size[key], key);
      if (!v) return v.error();
      if (!(*v > 0)) return make_error(diag(file, size[key], std::string(key) + ": must be positive"));
      m.extents[axis++] = *v;
    }
  }
  if (root["box_centre"]) {
    auto c = parse_vector3(file, root["box_centre"], "box_centre");
    if (!c) return c.error();
    m.box_centre = *c;
  }
  return m;
}

Result<ModelLibrary> load_model_library(const std::filesystem::path& dir) {
  ModelLibrary library;
  library.dir = dir;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return make_error(Diagnostic{dir.string(), 0, 0, "not a folder (expected a model library)"}.format());
  }
  std::vector<std::filesystem::path> folders;
  const auto index = dir / "library.yaml";
  if (std::filesystem::exists(index, ec)) {
    auto doc = detail::load_yaml_file(index.string());
    if (!doc) return doc.error();
    const auto models = (*doc)["models"];
    if (!models || !models.IsSequence()) {
      return make_error(diag(index.string(), *doc, "expected 'models: [folder, ...]'"));
    }
    for (const auto& item : models) {
      auto name = detail::get_string(index.string(), item, "models");
      if (!name) return name.error();
      if (!std::filesystem::is_directory(dir / *name, ec)) {
        return make_error(diag(index.string(), item, "no model folder '" + *name + "'"));
      }
      folders.push_back(dir / *name);
    }
  } else {
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.is_directory() && std::filesystem::exists(entry.path() / "model.yaml")) {
        folders.push_back(entry.path());
      }
    }
    std::sort(folders.begin(), folders.end());
  }
  for (const auto& folder : folders) {
    auto model = load_model(folder);
    if (!model) return model.error();
    if (library.find(model->id)) {
      return make_error(Diagnostic{(folder / "model.yaml").string(), 0, 0,
                                   "model id '" + model->id + "' is used twice in the library"}
                            .format());
    }
    library.models.push_back(std::move(*model));
  }
  if (library.models.empty()) {
    return make_error(Diagnostic{dir.string(), 0, 0, "the model library holds no model"}.format());
  }
  return library;
}

Status write_model(const ObjectModel& model, const std::filesystem::path& dir) {
  if (!model.cloud || model.cloud->empty()) {
    return make_error(dir.string() + ": error: the model " + model.id + " has no points");
  }
  auto num = [](double v) { return fmt::format("{}", v); };
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "id" << YAML::Value << model.id;
  out << YAML::Key << "category" << YAML::Value << model.category;
  out << YAML::Key << "name" << YAML::Value << model.name;
  out << YAML::Key << "colour" << YAML::Value << model.colour;
  out << YAML::Key << "shape" << YAML::Value << model.shape;
  out << YAML::Key << "symmetric" << YAML::Value << model.symmetric;
  out << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "length" << YAML::Value << num(model.extents.x()) << YAML::Key << "width" << YAML::Value
      << num(model.extents.y()) << YAML::Key << "height" << YAML::Value << num(model.extents.z())
      << YAML::EndMap;
  out << YAML::Key << "box_centre" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << num(model.box_centre.x()) << num(model.box_centre.y()) << num(model.box_centre.z())
      << YAML::EndSeq;
  if (!model.size_classes.empty()) {
    out << YAML::Key << "size_classes" << YAML::Value << YAML::BeginMap;
    for (const auto& c : model.size_classes) {
      out << YAML::Key << c.name << YAML::Value << YAML::Flow << YAML::BeginSeq << num(c.min)
          << num(c.max) << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  if (model.extra.IsMap()) {
    for (const auto& kv : model.extra) {
      if (!known_key(kv.first.Scalar())) out << YAML::Key << kv.first << YAML::Value << kv.second;
    }
  }
  out << YAML::EndMap;
  if (auto s = write_file_atomic(dir / "model.yaml", std::string(out.c_str()) + "\n"); !s) return s;

  if (!model.normals || model.normals->size() != model.cloud->size()) {
    return save_cloud_binary(dir / "cloud.pcd", *model.cloud);
  }
  pcl::PointCloud<pcl::PointXYZRGBNormal> full;
  full.resize(model.cloud->size());
  full.width = model.cloud->width;
  full.height = model.cloud->height;
  full.is_dense = model.cloud->is_dense;
  for (std::size_t i = 0; i < full.size(); ++i) {
    const auto& p = (*model.cloud)[i];
    const auto& n = (*model.normals)[i];
    auto& out = full[i];
    out.x = p.x;
    out.y = p.y;
    out.z = p.z;
    out.r = p.r;
    out.g = p.g;
    out.b = p.b;
    out.a = 255;
    out.normal_x = n.normal_x;
    out.normal_y = n.normal_y;
    out.normal_z = n.normal_z;
    out.curvature = n.curvature;
  }
  const auto path = dir / "cloud.pcd";
  const auto tmp = dir / ".cloud.pcd.tmp";
  pcl::PCDWriter writer;
  if (writer.writeBinary(tmp.string(), full) < 0) {
    return make_error(Diagnostic{path.string(), 0, 0, "cannot write"}.format());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return make_error(Diagnostic{path.string(), 0, 0, "cannot replace: " + ec.message()}.format());
  return {};
}

}  // namespace sortcell::scene
