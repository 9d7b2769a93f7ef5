// sortcell-bench-recognition: the measuring half of bench/recognition.
//
//   recognise --config CFG --pipeline NAME --set NAME --out FILE.jsonl [--stride K]
//             [--maps DIR] [--segmentation] [--warm-up] SCENE_DIR...
//       runs the cell's recogniser on each scene folder (scene.pcd, camera.yaml,
//       truth.xml) in one process and appends one JSON line per scene: load, pipeline
//       and map-writing times, per-stage times and the score against truth.xml (also
//       "seen": counting only the objects seen at least 10 %, truth.xml's `visible`).
//       --warm-up recognises every scene once, untimed, before the timed pass.
//   score --pipeline NAME --set NAME --out FILE.jsonl [--segmentation] --input LIST.tsv
//       scores maps made by another pipeline (lines: scene_dir, map.xml, pipeline_ms,
//       process_ms), so every pipeline is scored by the same code.
//   osd-truth --out DIR SCENE.pcd
//       turns an OSD cloud's per-point labels into truth.xml (one "object" per label
//       group 20-29, 30-39, ... at the centroid of its points) and camera.yaml (a Kinect's
//       intrinsics, identity pose; some OSD clouds are stored unorganised).
//   variants --from LIBRARY --count N --out DIR
//       a model library of N models: the given ones, then scaled and recoloured copies.
//
// --segmentation scores by position only (any name), for scenes whose truth has no
// classes (OSD). Times are steady-clock milliseconds.
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/perception/evaluation.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/model_library.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace sortcell;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int fail(const std::string& message) {
  std::cerr << "sortcell-bench-recognition: error: " << message << '\n';
  return 1;
}

// Every k-th row and column of an organised cloud: the same view at a lower density.
Frame thin_out(const Frame& frame, int k) {
  if (k <= 1 || frame.cloud->height <= 1) return frame;
  auto out = std::make_shared<Cloud>();
  const auto& in = *frame.cloud;
  out->width = (in.width + k - 1) / k;
  out->height = (in.height + k - 1) / k;
  out->is_dense = false;
  out->points.reserve(std::size_t{out->width} * out->height);
  for (std::uint32_t v = 0; v < in.height; v += k)
    for (std::uint32_t u = 0; u < in.width; u += k) out->points.push_back(in.at(u, v));
  Frame thinned = frame;
  thinned.cloud = out;
  auto& c = thinned.camera.intrinsics;
  c.width = static_cast<int>(out->width), c.height = static_cast<int>(out->height);
  c.fx /= k, c.fy /= k, c.cx /= k, c.cy /= k;
  return thinned;
}

// Segmentation score: each truth object takes the nearest unassigned recognition
// (named or unknown) within max_distance of its centre.
perception::SceneScore score_positions(const SemanticMap& found, const SemanticMap& truth,
                                       double max_distance) {
  perception::SceneScore s;
  std::vector<const SceneObject*> candidates;
  for (const auto& o : found.objects)
    if (o.category != "container") candidates.push_back(&o);
  std::vector<bool> used(candidates.size(), false);
  for (const auto& t : truth.objects) {
    if (t.category == "container") continue;
    ++s.truth;
    int best = -1;
    double best_d = max_distance;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const double d = (candidates[i]->pose.translation() - t.pose.translation()).norm();
      if (!used[i] && d <= best_d) best = static_cast<int>(i), best_d = d;
    }
    if (best < 0) {
      ++s.missed;
      continue;
    }
    used[best] = true;
    ++s.accurate;
    perception::ObjectError e;
    e.name = t.name;
    e.position_error = candidates[best]->pose.translation() - t.pose.translation();
    s.errors.push_back(e);
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) s.false_positives += used[i] ? 0 : 1;
  return s;
}

json score_json(const perception::SceneScore& s) {
  json errors = json::array();
  for (const auto& e : s.errors) {
    json j = {{"name", e.name},
              {"dx", e.position_error.x()},
              {"dy", e.position_error.y()},
              {"dz", e.position_error.z()},
              {"size", e.size_error}};
    if (e.rotation_deg) j["rot_deg"] = *e.rotation_deg;
    errors.push_back(j);
  }
  return {{"truth", s.truth},
          {"accurate", s.accurate},
          {"missed", s.missed},
          {"false", s.false_positives},
          {"unknown", s.unknown},
          {"distractors", s.distractors},
          {"distractors_named", s.distractors_named},
          {"errors", errors},
          {"notes", s.notes}};
}

struct Common {
  std::string pipeline, set, out;
  bool segmentation = false;
  double max_distance = 0.02;
};

// The truth objects that the "seen" score counts: seen at least this share (truth.xml's
// `visible`, as `sortcell eval --min-visible 0.1`).
constexpr double kMinVisible = 0.1;

// {"score": every truth object, "seen": only those seen at least kMinVisible (not for
// segmentation, whose truth has no `visible`)}.
Result<json> scores(const Common& c, const SemanticMap& found, const fs::path& scene_dir) {
  auto truth = scene::read_semantic_map(scene_dir / "truth.xml");
  if (!truth) return truth.error();
  if (c.segmentation)
    return json{{"score", score_json(score_positions(found, *truth, c.max_distance))}};
  perception::EvalOptions options;
  options.max_distance = c.max_distance;
  json out = {{"score", score_json(perception::score_scene(found, *truth, options))}};
  options.min_visible = kMinVisible;
  const perception::SceneScore seen = perception::score_scene(found, *truth, options);
  // Counts only: its errors and notes are the full score's, less the hidden objects'.
  out["seen"] = {{"truth", seen.truth},   {"accurate", seen.accurate},
                 {"missed", seen.missed}, {"false", seen.false_positives},
                 {"hidden", seen.hidden}, {"hidden_found", seen.hidden_found}};
  return out;
}

// A scene folder's frame (its camera.yaml, else the cell's camera), thinned to every
// stride-th row and column; `load_ms` is the reading alone.
Result<Frame> load_frame(const fs::path& dir, const Camera& cell_camera, int stride,
                         double& load_ms) {
  const auto t_load = Clock::now();
  Frame frame;
  frame.camera = cell_camera;
  if (fs::exists(dir / "camera.yaml")) {
    auto camera = scene::read_camera_yaml(dir / "camera.yaml");
    if (!camera) return camera.error();
    frame.camera = *camera;
  }
  auto cloud = scene::load_cloud(dir / "scene.pcd");
  if (!cloud) return cloud.error();
  frame.cloud = *cloud;
  frame.origin = (dir / "scene.pcd").string();
  load_ms = ms_since(t_load);
  return thin_out(frame, stride);
}

int recognise(const Common& c, const std::string& config_path, int stride, const std::string& maps,
              bool warm_up, const std::vector<std::string>& scenes) {
  const auto t_start = Clock::now();
  auto config = kernel::load_cell_config(config_path);
  if (!config) return fail(config.message());
  auto cell = kernel::Cell::open(std::move(*config));
  if (!cell) return fail(cell.message());
  auto recogniser = (*cell)->get<Recogniser>("recogniser");
  if (!recogniser) return fail(recogniser.message());
  const double startup_ms = ms_since(t_start);
  std::ofstream out(c.out, std::ios::app);
  if (!out) return fail(c.out + ": cannot open for appending");
  if (!maps.empty()) fs::create_directories(maps);

  const Camera& cell_camera = (*cell)->geometry().camera;
  double load_ms = 0;
  // Work a recogniser does on first meeting a model (global's lookup grids) is start-up,
  // not the per-scene cost a scaling curve compares: done here, untimed.
  if (warm_up)
    for (const auto& dir : scenes) {
      auto frame = load_frame(dir, cell_camera, stride, load_ms);
      if (!frame) return fail(frame.message());
      if (auto result = (*recogniser)->recognise(*frame); !result)
        return fail(frame->origin + ": " + result.message());
    }

  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const fs::path dir = scenes[i];
    auto loaded = load_frame(dir, cell_camera, stride, load_ms);
    if (!loaded) return fail(loaded.message());
    const Frame frame = std::move(*loaded);
    const std::size_t points = frame.cloud->size();

    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();  // process CPU time, all threads: robust to load
    auto result = (*recogniser)->recognise(frame);
    const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double pipeline_ms = ms_since(t0);
    if (!result) return fail(frame.origin + ": " + result.message());

    SemanticMap found;
    found.objects = result->objects;
    // Map writing: to a file when asked, else just the XML text (the same work minus I/O).
    const auto t_map = Clock::now();
    if (!maps.empty()) {
      const auto path = fs::path(maps) / (dir.filename().string() + ".xml");
      if (auto s = scene::write_semantic_map(path, found); !s) return fail(s.message());
    } else if (scene::format_semantic_map(found).empty()) {
      return fail("empty semantic map text");
    }
    const double map_ms = ms_since(t_map);

    auto s = scores(c, found, dir);
    if (!s) return fail(s.message());
    json stages = json::object();
    for (const auto& [stage, ms] : result->stage_ms) stages[stage] = ms;
    json line = {{"pipeline", c.pipeline},
                 {"set", c.set},
                 {"scene", dir.string()},
                 {"points", points},
                 {"stride", stride},
                 {"warm_up", warm_up},
                 {"load_ms", load_ms},
                 {"pipeline_ms", pipeline_ms},
                 {"cpu_ms", cpu_ms},
                 {"map_ms", map_ms},
                 {"stages", stages},
                 {"startup_ms", i == 0 ? startup_ms : 0.0},
                 {"found", found.objects.size()}};
    line.update(*s);
    out << line.dump() << '\n';
    out.flush();
  }
  return 0;
}

int score_list(const Common& c, const std::string& input) {
  std::ifstream in(input);
  if (!in) return fail(input + ": cannot read");
  std::ofstream out(c.out, std::ios::app);
  if (!out) return fail(c.out + ": cannot open for appending");
  std::string line_text;
  int line_no = 0;
  while (std::getline(in, line_text)) {
    ++line_no;
    if (line_text.empty()) continue;
    std::istringstream fields(line_text);
    std::string dir, map_path, pipeline_ms, process_ms, cpu_ms;
    if (!std::getline(fields, dir, '\t') || !std::getline(fields, map_path, '\t') ||
        !std::getline(fields, pipeline_ms, '\t') || !std::getline(fields, process_ms, '\t'))
      return fail(input + ":" + std::to_string(line_no) +
                  ":1: expected scene_dir<TAB>map.xml<TAB>pipeline_ms<TAB>process_ms[<TAB>cpu_ms]");
    std::getline(fields, cpu_ms, '\t');
    auto found = scene::read_semantic_map(map_path);
    if (!found) return fail(found.message());
    auto s = scores(c, *found, dir);
    if (!s) return fail(s.message());
    json line = {{"pipeline", c.pipeline},
                 {"set", c.set},
                 {"scene", dir},
                 {"pipeline_ms", std::stod(pipeline_ms)},
                 {"process_ms", std::stod(process_ms)},
                 {"cpu_ms", cpu_ms.empty() ? json(nullptr) : json(std::stod(cpu_ms))},
                 {"found", found->objects.size()}};
    line.update(*s);
    out << line.dump() << '\n';
  }
  return 0;
}

int osd_truth(const std::string& pcd, const std::string& out_dir) {
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  if (pcl::io::loadPCDFile(pcd, cloud) < 0) return fail(pcd + ": cannot read as a labelled PCD");
  std::map<std::uint32_t, std::pair<Eigen::Vector3d, int>> groups;
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.z) || p.label < 20) continue;  // 0 invalid, 1-9 table
    auto& [sum, n] = groups[p.label / 10];
    if (n == 0) sum.setZero();
    sum += p.getVector3fMap().cast<double>();
    ++n;
  }
  SemanticMap truth;
  for (const auto& [group, acc] : groups) {
    SceneObject o;
    o.id = static_cast<int>(group);
    o.category = "object";
    o.name = "object";
    o.pose.translation() = acc.first / static_cast<double>(acc.second);
    o.confidence = 1.0;
    truth.objects.push_back(o);
  }
  fs::create_directories(out_dir);
  if (auto s = scene::write_semantic_map(fs::path(out_dir) / "truth.xml", truth); !s)
    return fail(s.message());
  Camera camera;  // OSD was captured by a Kinect: the default intrinsics, identity pose
  if (auto s = scene::write_camera_yaml(fs::path(out_dir) / "camera.yaml", camera); !s)
    return fail(s.message());
  std::cout << out_dir << ": " << truth.objects.size() << " labelled objects\n";
  return 0;
}

// Copies of the library's models, scaled (0.7-1.3) and with the colour channels
// rotated, so a library of N models costs a recogniser what N real models would.
int variants(const std::string& from, int count, const std::string& out_dir) {
  auto library = scene::load_model_library(from);
  if (!library) return fail(library.message());
  const auto& base = library->models;
  for (int i = 0; i < count; ++i) {
    scene::ObjectModel m = base[static_cast<std::size_t>(i) % base.size()];
    const int round = i / static_cast<int>(base.size());
    if (round > 0) {
      const double scale = 0.7 + 0.6 * std::fmod(0.618034 * i, 1.0);
      auto cloud = std::make_shared<Cloud>(*m.cloud);
      for (auto& p : cloud->points) {
        p.getVector3fMap() *= static_cast<float>(scale);
        if (round % 3 == 1) std::swap(p.r, p.g);
        if (round % 3 == 2) std::swap(p.g, p.b);
      }
      m.cloud = cloud;
      m.extents *= scale, m.box_centre *= scale;
      for (auto& c : m.size_classes) c.min *= scale, c.max *= scale;
      m.id = m.id + "_v" + std::to_string(round);
      m.name = "variant";
      m.colour = "";
    }
    if (auto s = scene::write_model(m, fs::path(out_dir) / m.id); !s) return fail(s.message());
  }
  std::cout << out_dir << ": " << count << " models\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sortcell benchmarks: recognition measurements (see bench/README.md)"};
  app.require_subcommand(1);
  Common c;
  std::string config, maps, input, pcd, out_dir, from;
  int stride = 1, count = 10;
  bool warm_up = false;
  std::vector<std::string> scenes;
  const auto common = [&c](CLI::App* cmd) {
    cmd->add_option("--pipeline", c.pipeline, "Pipeline name for the results")->required();
    cmd->add_option("--set", c.set, "Scene set name for the results")->required();
    cmd->add_option("--out", c.out, "JSON lines file to append to")->required();
    cmd->add_flag("--segmentation", c.segmentation, "Score positions only, any name");
    cmd->add_option("--max-distance", c.max_distance, "Centre distance that counts (m)");
  };
  auto* rec = app.add_subcommand("recognise", "Run a cell's recogniser over scene folders");
  common(rec);
  rec->add_option("--config", config, "Cell config")->required()->check(CLI::ExistingFile);
  rec->add_option("--stride", stride, "Keep every K-th row and column")->check(CLI::Range(1, 16));
  rec->add_option("--maps", maps, "Write each recognised map here");
  rec->add_flag("--warm-up", warm_up, "Recognise every scene once, untimed, before the timed pass");
  rec->add_option("SCENE_DIR", scenes, "Scene folders")->required()->check(CLI::ExistingDirectory);
  auto* sc = app.add_subcommand("score", "Score maps made by another pipeline");
  common(sc);
  sc->add_option("--input", input, "TSV: scene_dir map.xml pipeline_ms process_ms")
      ->required()
      ->check(CLI::ExistingFile);
  auto* osd = app.add_subcommand("osd-truth", "truth.xml from an OSD cloud's labels");
  osd->add_option("PCD", pcd, "Labelled OSD cloud")->required()->check(CLI::ExistingFile);
  osd->add_option("--out", out_dir, "Scene folder to write")->required();
  auto* var = app.add_subcommand("variants", "A model library of N models");
  var->add_option("--from", from, "Model library")->required()->check(CLI::ExistingDirectory);
  var->add_option("--count", count, "Models")->check(CLI::Range(1, 1000));
  var->add_option("--out", out_dir, "Library folder to write")->required();
  CLI11_PARSE(app, argc, argv);
  if (rec->parsed()) return recognise(c, config, stride, maps, warm_up, scenes);
  if (sc->parsed()) return score_list(c, input);
  if (osd->parsed()) return osd_truth(pcd, out_dir);
  return variants(from, count, out_dir);
}
