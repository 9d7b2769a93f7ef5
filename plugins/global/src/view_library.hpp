// The views the classifier matches clusters against: each model of the library
// seen from many directions, measured like a scene cluster, embedded in one
// feature space and indexed by a k-d tree. Measurements are cached on disk.
#pragma once

#include <spdlog/logger.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "features.hpp"
#include "icp.hpp"
#include "sortcell/result.hpp"
#include "sortcell/scene/model_library.hpp"

namespace sortcell::global {

struct ViewOptions {
  int count = 60;                 // views per model
  double min_elevation_deg = 10;  // lowest viewing elevation above the model's x-y plane
  double distance = 1.2;          // virtual camera distance (m)
  double min_height = 0.006;      // points this close to the model's bottom are dropped (m)
  std::vector<double> scales{0.8, 0.9, 1.0, 1.1, 1.2};  // sizes the library stands for
};

// A model view: the model's rotation in the view's table frame and where its box
// centre lies relative to the visible points (frame coordinates, model at scale 1).
struct View {
  int model = 0;
  double scale = 1.0;
  Measurement measurement;
  Eigen::Matrix3d R_frame_model = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre_offset =
      Eigen::Vector3d::Zero();  // (lateral, depth) from the centroid, height
  double elevation = 0.0;       // of the view's camera above the model's x-y plane (rad)
};

struct Match {
  const View* view = nullptr;
  double distance = 0.0;  // L2 in the embedding
};

// The surface of a model that a fit uses. Built from views above a table, a model has
// no underside: right for a fruit resting as in its views, whose underside the table
// hides. `whole` has it filled (the top mirrored about mid-height): for a fruit that
// may lean or lie on others and so show some of it.
enum class ModelSurface { as_built, whole };

class ViewLibrary {
 public:
  ViewLibrary();
  ~ViewLibrary();
  ViewLibrary(ViewLibrary&&) noexcept;
  ViewLibrary& operator=(ViewLibrary&&) noexcept;

  // Renders and measures the views of every model, or reads them from
  // `cache_dir` when an earlier run left them there for the same models and options.
  static Result<ViewLibrary> build(scene::ModelLibrary library, const ViewOptions& views,
                                   const MeasureOptions& measure, const EmbeddingWeights& weights,
                                   const std::filesystem::path& cache_dir, spdlog::logger& log);

  // The k nearest views (by embedding distance), nearest first.
  std::vector<Match> nearest(const Measurement& cluster, int k) const;

  const scene::ModelLibrary& library() const { return library_; }
  const scene::ObjectModel& model(int index) const { return library_.models[index]; }
  const Cloud& cloud(int index, ModelSurface surface) const {
    return surface == ModelSurface::whole ? *whole_[index].cloud : *library_.models[index].cloud;
  }
  const ModelAligner& aligner(int index, ModelSurface surface) const {
    return surface == ModelSurface::whole ? whole_[index].aligner : aligners_[index];
  }
  double model_bottom(int index) const { return bottoms_[index]; }
  // The smallest flatness of the model's views seen from within `window` (rad) of
  // `elevation` (of all its views when the window holds none or is not positive;
  // infinite when it has none).
  double flattest_view(int index, double elevation, double window) const;
  std::size_t size() const { return views_.size(); }
  bool loaded_from_cache() const { return from_cache_; }

 private:
  struct Index;
  scene::ModelLibrary library_;
  std::vector<double> bottoms_;
  std::vector<ModelAligner> aligners_;
  struct Whole {  // a model's ModelSurface::whole and its aligner
    Cloud::ConstPtr cloud;
    ModelAligner aligner;
  };
  std::vector<Whole> whole_;
  std::vector<View> views_;
  MeasureOptions measure_;
  EmbeddingWeights weights_;
  std::size_t shape_bins_ = 0;
  std::unique_ptr<Index> index_;
  bool from_cache_ = false;
};

}  // namespace sortcell::global
