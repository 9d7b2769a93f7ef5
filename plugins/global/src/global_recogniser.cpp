// Recogniser `global`: segment first (table plane, clusters on the image grid),
// then name each cluster by the nearest model view in size, colour (and optionally
// global shape); the pose starts from that view (box centre behind the visible side,
// rotation in the table frame) and is fitted to the cluster by ICP; a fit that puts
// matter where the camera sees free space is rejected as unknown. A cluster no view
// explains (a pile) goes to the local-feature pipeline of core/localfeatures.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <unordered_set>

#include "features.hpp"
#include "sortcell/localfeatures/recogniser.hpp"
#include "sortcell/perception/colour.hpp"
#include "sortcell/perception/preprocess.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/model_library.hpp"
#include "view_library.hpp"
#include "worker_pool.hpp"

namespace sortcell::global {
namespace {

namespace pp = sortcell::perception;
using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
// Model points the free-space check projects: for a fit's verdict, and for ranking a
// cluster's starts (fewer: the dev sets' RMSE moved by 0.02 mm at most, and the pose stage
// got 0.5 ms faster per D scene; docs/recognition.md).
constexpr std::size_t kFreeSpaceSamples = 500;
constexpr std::size_t kScreenFreeSpaceSamples = 150;
// The finer yaws are tried only for a cluster whose border meets nearer surfaces on at
// most this share: where a neighbour hides part of a fruit, its silhouette no longer
// pins the yaw and a wrong one can fit the rest better.
constexpr double kFineYawsMaxOccluded = 0.05;
// The colour correction reads at least this many clusters: one fruit's colour cannot be
// told from a cast on it (a pear under a red lamp looks like a lemon).
constexpr std::size_t kColourMinClusters = 3;
// fit_along_axis: elongated points have this many times their second principal variance
// along the first; the cluster's axis rises at most kMaxAxisTilt (rad); its fit
// contradicts at most kAxisMaxViolation of free space, and the camera sees at least
// kAxisMinCoverage of the model surface turned to it.
constexpr double kMinElongation = 4.0;
constexpr double kMaxAxisTilt = 0.7;
constexpr double kAxisMaxViolation = 0.02;
constexpr double kAxisMinCoverage = 0.5;
// A views' fit shrunk for its overhang (`max_overhang`) keeps the smaller size when its
// residual is at most this many times the old one.
constexpr double kShrunkRmsTolerance = 1.1;
// Sizes are chosen again in steps of this share of the fit's.
constexpr double kSizeStep = 0.05;
// fit_from_seeds fits each model's kSeedFitsPerModel best-screened starts; it refuses
// a fit whose own points cover less than kSeedMinCoverage of the surface it turns to the
// camera. Its outline goes on where a neighbouring pixel lies within kSeedStep in depth
// (more at long range: continued_share) and kSeedChromaStep in chromaticity.
constexpr int kSeedFitsPerModel = 2;
constexpr double kSeedMinCoverage = 0.35;
constexpr double kSeedStep = 0.006;
constexpr double kSeedChromaStep = 0.05;
// A point within kFlatBand of a plane lies on it (flat_excess).
constexpr double kFlatBand = 0.0025;
// A fallback object the local-feature pipeline sees less of than it asks of a whole
// region is partly seen (`fallback_min_visible`).
const double kFullySeen = sortcell::localfeatures::Options{}.min_visible;

// `pose` turned by `angle` about the line through `centre` along `axis`.
Eigen::Isometry3d turned(const Eigen::Isometry3d& pose, const Eigen::Vector3d& centre,
                         const Eigen::Vector3d& axis, double angle) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  turn.translation() = centre - turn.linear() * centre;
  return turn * pose;
}

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Where a named object's model stands: robot point = pose * (scale * model point).
struct Placement {
  int model = -1;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double scale = 1.0;
};

struct Candidate {
  Match match;
  std::vector<Match> alternatives;  // the nearest views, nearest first (match among them)
  Measurement measurement;
  pp::Indices indices;
};

}  // namespace

class GlobalRecogniser final : public Recogniser {
 public:
  static ParamSpecs parameters() {
    return {
        required(param_path("models", std::nullopt, "folder of object models")),
        param_bool("crop_to_table", true, "keep only points above the cell's table work area"),
        param_double("max_object_height", 0.30, 0.01, 2.0,
                     "highest object top above the table (m)"),
        param_double("plane_distance", 0.008, 0.001, 0.05,
                     "RANSAC table-plane inlier distance (m)"),
        param_int("plane_iterations", 200, 10, 10000, "RANSAC iterations of the plane fit"),
        param_double("plane_max_tilt_deg", 15.0, 0.0, 90.0,
                     "largest angle of the table normal from robot z; 0 = any plane"),
        param_double("plane_max_offset", 0.05, 0.0, 1.0,
                     "fitted plane farther than this from the cell's table height is ignored (m)"),
        param_double("min_height", 0.006, 0.0, 0.05, "points lower above the table are table (m)"),
        param_double("min_height_noise", 0.0021, 0.0, 0.1,
                     "the most table noise min_height holds for (RMS of the table's points "
                     "about its plane, m): a noisier frame raises it in proportion; 0 = fixed"),
        param_double("cluster_tolerance", 0.008, 0.001, 0.1, "largest gap inside a cluster (m)"),
        param_double("cluster_range_tolerance", 0.005, 0.0, 0.1,
                     "farther from the camera the gap allowed grows to this times the squared "
                     "range (m per m^2), where that is larger: a depth sensor's steps grow so "
                     "(a Kinect v1's: 0.0032); 0 = cluster_tolerance everywhere"),
        param_int("cluster_pixel_radius", 2, 1, 8, "organised clustering neighbourhood (pixels)"),
        param_int("min_cluster_points", 40, 3, 1000000, "smaller clusters are noise"),
        param_int("mixed_outline_rings", 2, 0, 8,
                  "pixels a cluster's outline is peeled where it shows the colour of the "
                  "surface behind it (depth bled over the edge); 0 = keep every point"),
        param_double("mixed_outline_contrast", 40.0, 0.0, 442.0,
                     "least RGB distance (0-255) between a cluster and the surface beyond its "
                     "outline for the outline to be peeled there"),
        param_double("mixed_outline_step", 0.015, 0.0, 1.0,
                     "least depth step from a cluster's outline to the surface beyond it for "
                     "the outline to be peeled there (m)"),
        param_int("max_cluster_points", 200000, 10, 10000000, "larger clusters are dropped"),
        param_string("descriptor", "none", "global shape descriptor (none: size and colour only)",
                     {"none", "vfh", "cvfh", "esf"}),
        param_double("descriptor_voxel", 0.005, 0.001, 0.05,
                     "down-sampling before the descriptor (m)"),
        param_double("normal_radius", 0.015, 0.003, 0.1, "normal estimation radius (m)"),
        param_double("size_sigma", 0.08, 0.01, 1.0, "log-size difference worth one distance unit"),
        param_double("size_softening", 0.005, 0.0, 0.1,
                     "added to every size before the log ratio (m): thin extents are noisy"),
        param_double("colour_weight", 2.0, 0.0, 100.0, "weight of the colour histogram distance"),
        param_int("hue_bins", 36, 4, 72, "hue bins of the colour histogram (360 / bins degrees)"),
        param_double("colour_noise", 0.0, 0.0, 0.2,
                     "a colour channel's noise (0..1) each hue vote is spread by; 0 = one bin"),
        param_double("shape_weight", 1.0, 0.0, 100.0, "weight of the shape descriptor distance"),
        param_double("max_match_distance", 1.25, 0.01, 100.0,
                     "embedding distance above which the views do not name a cluster (it is "
                     "then parted by colour, else left to the fallback)"),
        param_int("views", 60, 4, 2000, "rendered views per model"),
        param_double("view_min_elevation_deg", 10.0, -90.0, 90.0, "lowest view elevation (deg)"),
        param_doubles("scales", {0.8, 0.9, 1.0, 1.1, 1.2}, "model sizes the views stand for"),
        param_double("colour_split", 0.1, 0.0, 1.0,
                     "a cluster that matches nothing is parted where neighbouring points' "
                     "chromaticities differ by more than this, each part then matched alone; "
                     "0 = no colour split"),
        param_int("max_split", 1, 1, 8,
                  "most objects a cluster is split into by k-means when it matches nothing "
                  "(before the fallback); 1 = no split"),
        param_string("icp", "all", "which models get their pose fitted by ICP",
                     {"none", "asymmetric", "all"}),
        param_int("icp_iterations", 8, 1, 200, "ICP iterations"),
        param_int("icp_screen_iterations", 4, 1, 200,
                  "ICP iterations of the short fits that rank a cluster's start poses"),
        param_double("clean_violation", 0.01, 0.0, 1.0,
                     "a views' fit contradicting more than this share of free space is "
                     "searched again from every start and `fine_yaws` more (unless "
                     "neighbours hide part of its cluster); the lowest cost wins"),
        param_int("fine_yaws", 12, 0, 72,
                  "resting yaws, evenly spread, tried in that search besides the quarter "
                  "turns; 0 = none (the other starts are still refined)"),
        param_int("icp_points", 200, 10, 100000, "cluster points (evenly spread) the ICP fits"),
        param_string("icp_metric", "plane",
                     "what ICP minimises: distances to the nearest model "
                     "points, or to the model's tangent planes there",
                     {"point", "plane"}),
        param_double("icp_max_distance", 0.01, 0.001, 0.1, "ICP correspondence distance (m)"),
        param_double("icp_min_inliers", 0.6, 0.0, 1.0,
                     "refined objects with fewer cluster points near the model are unknown"),
        param_double("icp_max_rms", 0.0027, 0.0, 0.1,
                     "refined objects whose inliers lie farther from the model (RMS, m) are "
                     "unknown: a box or can fitted by a fruit model; 0 = no check"),
        param_double("icp_max_rms_noise", 0.0017, 0.0, 0.1,
                     "the sensor noise icp_max_rms holds for (RMS of the table's points about "
                     "its plane, m): a noisier frame's bound grows by its excess in quadrature; "
                     "0 = a fixed bound (fallback_max_rmse stays fixed: grown, it let "
                     "distractors through)"),
        param_double("free_space_tolerance", 0.01, 0.001, 0.1,
                     "a fitted model point is contradicted where the sensor saw this far behind "
                     "it (m)"),
        param_double("free_space_margin", 0.005, 0.0, 0.05,
                     "image neighbourhood (m at the point's depth) that must all see farther"),
        param_double("max_overhang", 0.08, 0.0, 1.0,
                     "a fit whose surface turned to the camera is seen past on more than this "
                     "share is shrunk, in 5 % steps, until it is not; 0 = keep its size"),
        param_double("min_flatness_ratio", 0.8, 0.0, 1.0,
                     "objects whose points lie flatter than this share of their model's flattest "
                     "view are unknown (a disc or box face fitted by a fruit's cap); 0 = no check"),
        param_double("flatness_elevation_window_deg", 15.0, 0.0, 90.0,
                     "the flattest view is taken among the model's views seen from within this "
                     "many degrees of the camera's elevation over the object; 0 = every view"),
        param_double("max_free_space_violation", 0.15, 0.0, 1.0,
                     "objects with a larger fraction of contradicted model points are unknown; "
                     "0 = no check"),
        param_double("rest_max_tilt_deg", 30.0, 0.0, 90.0,
                     "fits of models that are not symmetric leaning less than this (deg) are "
                     "tried upright, turning only about the table's normal; 0 = never"),
        param_double("rest_rms_tolerance", 0.5, 0.0, 10.0,
                     "the upright fit is kept when its inlier RMS is at most this fraction "
                     "above the free fit's"),
        param_string("fallback", "cshot",
                     "local-feature pipeline for clusters no view explains (piles, fruit on "
                     "fruit); none = report them unknown",
                     {"none", "cshot", "fpfh"}),
        param_double("fallback_min_support", 0.15, 0.0, 1.0,
                     "share of a cluster's free points one fallback object must explain (one "
                     "fruit of a pile of three explains about a third)"),
        param_double("fallback_min_visible", 0.3, 0.0, 1.0,
                     "share of a fallback object's model surface turned to the camera that its "
                     "points must show; below the pipeline's own 0.4 (partly seen: a fruit "
                     "behind others) only a symmetric model is kept, and only when the camera "
                     "sees past at most max_overhang of that surface"),
        param_double("fallback_icp_distance", 0.008, 0.002, 0.05,
                     "correspondence distance of the fallback's ICP refinement (m): shorter than "
                     "the cshot recogniser's 12 mm, so a fit is not pulled onto a touching fruit"),
        param_double("fallback_min_colour", 0.6, 0.0, 1.0,
                     "fallback objects whose points' chromaticity agrees less with the model's "
                     "(the fallback's colour score, 0..1) are refused: a blue box is no apple "
                     "however well it fits; 0 = no check"),
        param_double("fallback_max_rmse", 0.003, 0.0, 0.1,
                     "fallback objects whose supporting points lie farther from the model (RMS, "
                     "m) are refused: a fruit fitted into a box, can or disc; 0 = no check"),
        param_double("fallback_max_free_space", 0.1, 0.0, 1.0,
                     "fallback objects contradicting a larger fraction of free space once their "
                     "size is chosen again are refused (a banana laid over a can); 0 = only "
                     "max_free_space_violation"),
        param_double("fallback_min_centre_height", 0.25, 0.0, 1.0,
                     "fallback objects whose centre lies less than this share of their "
                     "smallest extent above the table are refused: a solid fruit's centre is "
                     "about half of it up, so such an object would be sunk into the table; "
                     "0 = off"),
        param_double("fallback_rescale", 0.15, 0.0, 0.5,
                     "the sizes of the fallback's objects (and of the axis fit's) are chosen "
                     "again within this share of their own, in 5 % steps, by the fit and free "
                     "space (the fallback's ICP cannot shrink a model too large); 0 = keep"),
        param_double("fallback_second_rescale", 0.1, 0.0, 0.5,
                     "after a passing refit, each fallback object's points are taken again from "
                     "where the refit put it and its size chosen once more within this share "
                     "(5 % steps), then refitted; kept when that refit passes; 0 (or "
                     "fallback_rescale 0) = one round"),
        param_bool("fallback_refit", true,
                   "each fallback object is fitted again like a views' fit, on the cluster's "
                   "points nearest it, from its pose and that pose turned a quarter and a half "
                   "turn about the vertical (asymmetric models), then stood on the table and "
                   "shrunk where the camera sees past it; one the free-space check alone "
                   "refused is kept when this fit passes"),
        param_bool("grow_from_ends", true,
                   "the size search of the fallback's objects, the axis fit and the seeds also "
                   "grows a model that is not symmetric with either end of its principal axis "
                   "kept in place (a banana fitted short of a hidden end); false = about its "
                   "box centre only"),
        param_double("fallback_drop", 0.005, 0.0, 0.1,
                     "the refit of a fallback object of an elongated model whose lowest point "
                     "stands more than this above the table (m) also starts it resting on the "
                     "table, turned each way: a banana of a pile the pipeline raised; 0 = "
                     "never"),
        param_bool("fill_underside", true,
                   "the refit of the fallback's objects and the axis fit use each model with "
                   "its underside filled by its top mirrored about mid-height: a model built "
                   "from views above a table has none, and a leaning fruit shows some"),
        param_bool("colour_correction", true,
                   "per frame, the tone curve and the red and blue gains under which the "
                   "clusters' colours lie nearest the model library's views, applied before "
                   "any colour is read (another camera, lamp or renderer)"),
        param_double("colour_correction_prior", 1.5, 0.0, 100.0,
                     "what a correction costs against the clusters' view distances, per unit "
                     "of its logarithms (power, red, blue): a frame without a cast stays as it "
                     "is"),
        param_bool("axis_fit", true,
                   "a cluster the fallback names nothing in is fitted by the elongated models "
                   "of its colour along its principal axis, however tilted (checked strictly: "
                   "almost no free space contradicted, most of the model's visible surface "
                   "seen)"),
        param_double("seed_spacing", 0.02, 0.0, 0.1,
                     "a cluster the fallback and the axis fit name nothing in is fitted by the "
                     "models of its colour started at seeds this far apart over it (m); 0 = off"),
        param_double("seed_max_continued", 0.05, 0.0, 1.0,
                     "a seeded fit whose outline the surface goes on past (a neighbouring pixel "
                     "within 6 mm in depth and of its colour) on more than this share is "
                     "refused: a fruit model fitted to a patch of a can, a mug or a larger "
                     "fruit; 1 = no check"),
        param_double("seed_max_continued_elongated", 0.25, 0.0, 1.0,
                     "seed_max_continued for the elongated models (a banana): a long side "
                     "lies against its neighbours over more of its outline"),
        param_double("seed_max_flat_excess", 0.23, 0.0, 1.0,
                     "a seeded fit whose points lie on one plane (within 2.5 mm) by more than "
                     "this share beyond the model's own surface turned to the camera is "
                     "refused: a fruit model fitted to a can's lid or a box's face; 0 = off"),
        param_int("explain_rounds", 1, 0, 4,
                  "after the fallback named objects in a cluster, its points no object explains "
                  "are clustered and recognised again (views, then fallback) this many times; 0 = "
                  "off"),
        param_double("explain_distance", 0.01, 0.001, 0.05,
                     "a cluster point within this of a named object's model surface is explained "
                     "by it (m)"),
        param_int("threads", 2, 1, 64,
                  "threads that name the clusters, fit their poses and run the fallback, one "
                  "cluster each"),
        param_int("seed", 42, 0, 1 << 30, "RANSAC seed"),
    };
  }

 protected:
  Status on_configure(const Context& ctx, const Params& p) override {
    plane_.distance = p.get_double("plane_distance");
    plane_.max_iterations = static_cast<int>(p.get_int("plane_iterations"));
    plane_.max_tilt_deg = p.get_double("plane_max_tilt_deg");
    plane_.seed = static_cast<std::uint32_t>(p.get_int("seed"));
    plane_.min_inlier_fraction = 0.05;
    plane_max_offset_ = p.get_double("plane_max_offset");
    crop_ = p.get_bool("crop_to_table");
    max_height_ = p.get_double("max_object_height");
    min_height_ = p.get_double("min_height");
    min_height_noise_ = p.get_double("min_height_noise");
    mixed_outline_.rings = static_cast<int>(p.get_int("mixed_outline_rings"));
    mixed_outline_.min_contrast = p.get_double("mixed_outline_contrast");
    mixed_outline_.min_step = p.get_double("mixed_outline_step");
    cluster_.tolerance = p.get_double("cluster_tolerance");
    cluster_.range_tolerance = p.get_double("cluster_range_tolerance");
    cluster_.pixel_radius = static_cast<int>(p.get_int("cluster_pixel_radius"));
    cluster_.min_size = static_cast<int>(p.get_int("min_cluster_points"));
    cluster_.max_size = static_cast<int>(p.get_int("max_cluster_points"));
    max_distance_ = p.get_double("max_match_distance");
    max_split_ = static_cast<int>(p.get_int("max_split"));
    colour_split_ = cluster_;
    colour_split_.chromaticity_tolerance = p.get_double("colour_split");
    threads_ = static_cast<int>(p.get_int("threads"));
    pool_.reset();  // joins the last configuration's threads
    pool_ = std::make_unique<WorkerPool>(static_cast<std::size_t>(threads_ - 1));
    explain_rounds_ = static_cast<int>(p.get_int("explain_rounds"));
    fallback_max_rmse_ = p.get_double("fallback_max_rmse");
    fallback_min_colour_ = p.get_double("fallback_min_colour");
    fallback_max_free_space_ = p.get_double("fallback_max_free_space");
    fallback_min_centre_height_ = p.get_double("fallback_min_centre_height");
    fallback_rescale_ = p.get_double("fallback_rescale");
    fallback_refit_ = p.get_bool("fallback_refit");
    fallback_second_rescale_ = p.get_double("fallback_second_rescale");
    fallback_drop_ = p.get_double("fallback_drop");
    fallback_min_visible_ = p.get_double("fallback_min_visible");
    grow_from_ends_ = p.get_bool("grow_from_ends");
    leaning_ = p.get_bool("fill_underside") ? ModelSurface::whole : ModelSurface::as_built;
    axis_fit_ = p.get_bool("axis_fit");
    seed_spacing_ = p.get_double("seed_spacing");
    seed_max_continued_ = p.get_double("seed_max_continued");
    seed_max_continued_elongated_ = p.get_double("seed_max_continued_elongated");
    seed_max_flat_excess_ = p.get_double("seed_max_flat_excess");
    colour_correction_ = p.get_bool("colour_correction");
    colour_prior_ = p.get_double("colour_correction_prior");
    explain_distance_ = p.get_double("explain_distance");
    icp_mode_ = p.get_string("icp");
    icp_.iterations = static_cast<int>(p.get_int("icp_iterations"));
    screen_iterations_ = static_cast<int>(p.get_int("icp_screen_iterations"));
    clean_violation_ = p.get_double("clean_violation");
    fine_yaws_ = static_cast<int>(p.get_int("fine_yaws"));
    icp_points_ = static_cast<std::size_t>(p.get_int("icp_points"));
    icp_.point_to_plane = p.get_string("icp_metric") == "plane";
    icp_.max_distance = p.get_double("icp_max_distance");
    icp_min_inliers_ = p.get_double("icp_min_inliers");
    icp_max_rms_ = p.get_double("icp_max_rms");
    icp_max_rms_noise_ = p.get_double("icp_max_rms_noise");
    free_space_tolerance_ = p.get_double("free_space_tolerance");
    free_space_margin_ = p.get_double("free_space_margin");
    rest_max_tilt_deg_ = p.get_double("rest_max_tilt_deg");
    rest_rms_tolerance_ = p.get_double("rest_rms_tolerance");
    max_free_space_violation_ = p.get_double("max_free_space_violation");
    max_overhang_ = p.get_double("max_overhang");
    min_flatness_ratio_ = p.get_double("min_flatness_ratio");
    flatness_window_ = p.get_double("flatness_elevation_window_deg") * kPi / 180;
    auto kind = parse_descriptor(p.get_string("descriptor"));
    if (!kind) return kind.error();
    measure_.descriptor.kind = *kind;
    measure_.colour.hue_bins = static_cast<int>(p.get_int("hue_bins"));
    measure_.colour.colour_noise = static_cast<float>(p.get_double("colour_noise"));
    measure_.descriptor.voxel = p.get_double("descriptor_voxel");
    measure_.descriptor.normal_radius = p.get_double("normal_radius");
    EmbeddingWeights weights;
    weights.size_sigma = p.get_double("size_sigma");
    weights.size_softening = p.get_double("size_softening");
    weights.colour_weight = p.get_double("colour_weight");
    weights.shape_weight = p.get_double("shape_weight");
    ViewOptions views;
    views.count = static_cast<int>(p.get_int("views"));
    views.min_elevation_deg = p.get_double("view_min_elevation_deg");
    views.min_height = min_height_;
    views.scales = p.get_doubles("scales");
    if (views.scales.empty()) return make_error("parameter 'scales' must not be empty");
    for (double s : views.scales)
      if (!(s > 0.1 && s < 10))
        return make_error("parameter 'scales': values must lie in (0.1, 10)");
    min_scale_ = *std::min_element(views.scales.begin(), views.scales.end());
    max_scale_ = *std::max_element(views.scales.begin(), views.scales.end());
    if (ctx.cell) cell_ = *ctx.cell;

    const auto t0 = Clock::now();
    auto library = scene::load_model_library(p.get_path("models"));
    if (!library) return library.error();
    auto built =
        ViewLibrary::build(std::move(*library), views, measure_, weights, ctx.cache_dir, log());
    if (!built) return built.error();
    views_ = std::move(*built);
    model_axes_.clear();
    for (std::size_t m = 0; m < views_.library().models.size(); ++m) {
      std::vector<Eigen::Vector3d> points;
      for (const auto& q : *views_.model(static_cast<int>(m)).cloud)
        points.push_back(q.getVector3fMap().cast<double>());
      model_axes_.push_back(principal_axis(points));
    }
    log().info("{} model views ready in {:.0f} ms{}", views_.size(), ms_since(t0),
               views_.loaded_from_cache() ? " (cache)" : "");
    return configure_fallback(p.get_string("fallback"), p.get_double("fallback_min_support"),
                              p.get_double("fallback_icp_distance"), ctx);
  }

  Result<Recognition> do_recognise(const Frame& frame) override {
    if (!frame.cloud) return make_error("frame from " + frame.origin + " has no cloud");
    Recognition out;
    auto t = Clock::now();
    auto stage = [&](const char* name) {
      out.stage_ms.emplace_back(name, ms_since(t));
      t = Clock::now();
    };

    const Cloud* cloud = &robot_frame_.cloud;
    const Eigen::Vector3d camera = frame.camera.T_robot_camera.translation();
    cluster_.viewpoint = colour_split_.viewpoint = camera;
    pp::to_robot_frame_and_crop(
        *frame.cloud, frame.camera.T_robot_camera,
        crop_ ? pp::work_area(cell_, 0.05, max_height_) : pp::WorkArea::all(), robot_frame_);
    stage("preprocess");

    const pp::Plane plane = table_plane(robot_frame_.positions, camera);
    // Sensor noise adds to a fit's residual in quadrature: the views' residual bound grows
    // by what this frame's noise exceeds the noise it was set at. The height below which
    // a point is table grows in proportion to the noise past the most it was set for
    // (frames of one camera vary: the default one's show 1.7-1.8 mm), so that a noisier
    // camera's table does not rise into clusters.
    rms_bound_ = icp_max_rms_;
    floor_height_ = min_height_;
    if (icp_max_rms_noise_ > 0 || min_height_noise_ > 0) {
      const double noise = table_noise(robot_frame_.positions, plane);
      if (icp_max_rms_ > 0 && icp_max_rms_noise_ > 0)
        rms_bound_ =
            std::sqrt(icp_max_rms_ * icp_max_rms_ +
                      std::max(0.0, noise * noise - icp_max_rms_noise_ * icp_max_rms_noise_));
      if (min_height_noise_ > 0)
        floor_height_ = min_height_ * std::max(1.0, noise / min_height_noise_);
      log().debug("table noise {:.4f} m: residual bound {:.4f} m, table up to {:.4f} m", noise,
                  rms_bound_, floor_height_);
    }
    const pp::Indices above = pp::above_plane(robot_frame_, plane, floor_height_, max_height_);
    stage("plane");

    pp::Clusters clusters = pp::cluster(*cloud, above, cluster_);
    if (mixed_outline_.rings > 0) peel_mixed_outlines(*frame.cloud, clusters);
    stage("cluster");

    TableFrame table;
    table.up = plane.coefficients.head<3>();
    table.offset = plane.coefficients[3];
    table.camera = camera;
    if (colour_correction_ && clusters.size() >= kColourMinClusters) {
      const pp::ColourCorrection c = colour_correction(*cloud, clusters, table);
      // Said at info: a camera corrected frame after frame wants its white balance set.
      log().log(c.identity() ? spdlog::level::debug : spdlog::level::info,
                "colour correction: power {:.3f}, red x{:.3f}, blue x{:.3f}", c.gamma, c.red,
                c.blue);
      if (!c.identity()) pp::correct_colours(pp::colour_table(c), above, robot_frame_.cloud);
    }
    stage("colour");

    // Clusters are independent of each other from here on: one thread each names a
    // cluster's parts and fits their poses (a cluster's points stay in its cache).
    struct Part {
      Candidate candidate;
      SceneObject object;
    };
    std::vector<std::vector<Part>> named(clusters.size());
    pool_->for_each_index(clusters.size(), [&](std::size_t i) {
      if (context().stopping()) return;
      for (auto& c : classify(*cloud, clusters[i], table)) {
        SceneObject o = describe(*cloud, c, table, frame);
        named[i].push_back({std::move(c), std::move(o)});
      }
    });
    std::vector<const Candidate*> unexplained;
    for (auto& parts : named)
      for (auto& part : parts) {
        if (part.object.name == "unknown" && fallback_)
          unexplained.push_back(&part.candidate);
        else
          out.objects.push_back(std::move(part.object));
      }
    stage("classify+pose");

    if (fallback_) {
      std::vector<std::vector<SceneObject>> local(unexplained.size());
      pool_->for_each_index(unexplained.size(), [&](std::size_t i) {
        if (!context().stopping()) local[i] = explain(*cloud, *unexplained[i], table, frame, 0);
      });
      for (auto& objects : local)
        for (auto& o : objects) out.objects.push_back(std::move(o));
      stage("fallback");
    }
    drop_interpenetrating(out.objects);
    int id = 1;
    for (auto& o : out.objects) o.id = id++;
    return out;
  }

 private:
  // Outline pixels that show what lies beyond a cluster leave it and the frame: a depth
  // that bled over an edge is no measurement of either surface.
  void peel_mixed_outlines(const Cloud& image, pp::Clusters& clusters) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (auto& c : clusters) {
      const pp::Indices mixed = pp::mixed_outline(image, c, mixed_outline_);
      if (mixed.empty()) continue;
      log().debug("cluster of {} points: {} outline points show the surface behind it", c.size(),
                  mixed.size());
      for (int i : mixed) {
        auto& p = robot_frame_.cloud[static_cast<std::size_t>(i)];
        p.x = p.y = p.z = nan;
      }
      std::erase_if(c, [&](int i) {
        return !std::isfinite(robot_frame_.cloud[static_cast<std::size_t>(i)].z);
      });
    }
    std::erase_if(clusters, [&](const pp::Indices& c) {
      return static_cast<int>(c.size()) < cluster_.min_size;
    });
  }

  // The correction under which the clusters look most like fruit of the library: each
  // cluster's colour histogram (on a sample of its points) is taken again under each
  // candidate, and the candidate whose clusters lie nearest their nearest views (each
  // counted at most max_match_distance, so a cluster that is no fruit weighs the same
  // under every candidate) wins, once it has paid `colour_correction_prior` per unit of
  // its logarithms: without that price a pile's clusters, which match nothing, moved
  // uncast frames of the H dev sets to corrections that lost up to 5 % of their fruit.
  pp::ColourCorrection colour_correction(const Cloud& cloud, const pp::Clusters& clusters,
                                         const TableFrame& table) const {
    constexpr std::size_t kSample = 128;
    struct Seen {
      Measurement measurement;
      Cloud sample;
    };
    std::vector<Seen> seen;
    for (const auto& c : clusters) {
      Seen s;
      const std::size_t step = std::max<std::size_t>(1, c.size() / kSample);
      for (std::size_t k = 0; k < c.size(); k += step) s.sample.push_back(cloud[c[k]]);
      s.measurement = measure(s.sample, table, measure_);  // its sizes, from the sample
      seen.push_back(std::move(s));
    }
    auto cost = [&](const pp::ColourCorrection& correction) {
      const pp::ColourTable t = pp::colour_table(correction);
      double total = colour_prior_ *
                     (std::abs(std::log(correction.gamma)) + std::abs(std::log(correction.red)) +
                      std::abs(std::log(correction.blue)));
      Measurement m;
      for (const Seen& s : seen) {
        m = s.measurement;
        std::fill(m.colour.begin(), m.colour.end(), 0.f);
        for (const auto& p : s.sample)
          pp::add_colour_vote(m.colour, pp::to_hsv(t[0][p.r], t[1][p.g], t[2][p.b]),
                              1.f / static_cast<float>(s.sample.size()), measure_.colour);
        const auto near = views_.nearest(m, 1);
        total += near.empty() ? max_distance_ : std::min(near.front().distance, max_distance_);
      }
      return total;
    };
    // A pattern search on the logarithms of the power and the gains: each step scores
    // the six corrections one step up or down one of them and moves to the lowest, or
    // else halves the step. When the first step finds nothing lower than no correction,
    // the frame is read as it is; when it does, the powers 0.45 .. 2.2 are scanned first
    // (a wrong tone curve is the larger error, and a gain can mimic part of it).
    pp::ColourCorrection best;
    double best_cost = cost(best);
    auto try_correction = [&](const pp::ColourCorrection& c) {
      const double c_cost = cost(c);
      if (c_cost >= best_cost) return false;
      best_cost = c_cost, best = c;
      return true;
    };
    bool scanned = false;
    for (double tone = 0.35, gain = 0.2; gain >= 0.05;) {
      const pp::ColourCorrection centre = best;
      bool moved = false;
      for (int k = 0; k < 6; ++k) {
        pp::ColourCorrection c = centre;
        double& value = k < 2 ? c.gamma : k < 4 ? c.red : c.blue;
        value *= std::exp((k % 2 ? -1.0 : 1.0) * (k < 2 ? tone : gain));
        moved = try_correction(c) || moved;
      }
      if (!moved && centre.identity()) break;
      if (!scanned) {
        scanned = true;
        for (int k = -4; k <= 4; ++k)
          if (k != 0) try_correction({std::exp(0.2 * k), 1.0, 1.0});
        continue;
      }
      if (!moved) tone /= 2, gain /= 2;
    }
    return best;
  }

  // The RANSAC table plane; the cell's table top when none is found (or the one
  // found lies too far from it), so that a lone object still has a floor.
  pp::Plane table_plane(const pp::Positions& points, const Eigen::Vector3d& camera) const {
    pp::Plane fallback;
    fallback.coefficients = Eigen::Vector4d(0, 0, 1, -cell_.table_min.z());
    auto fitted = pp::fit_plane(points, plane_);
    if (!fitted) {
      log().debug("table plane: {}; using the cell's table", fitted.message());
      return fallback;
    }
    pp::Plane plane = *fitted;
    if (plane.signed_distance(camera) < 0) plane.coefficients = -plane.coefficients;
    if (plane_.max_tilt_deg > 0 && plane_max_offset_ > 0) {
      const Eigen::Vector3d centre = 0.5 * (cell_.table_min + cell_.table_max);
      if (std::abs(plane.signed_distance(centre)) > plane_max_offset_) {
        log().debug("fitted plane lies off the cell's table; using the table");
        return fallback;
      }
    }
    return plane;
  }

  // The RMS distance of the table's points (those within the RANSAC inlier distance) to
  // the plane: the sensor's noise where the objects stand.
  double table_noise(const pp::Positions& points, const pp::Plane& plane) const {
    double sum2 = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < points.size(); i += 16) {
      const double d = plane.signed_distance(points[i].cast<double>());
      if (std::abs(d) < plane_.distance) sum2 += d * d, ++n;
    }
    return n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  }

  Candidate match(const Cloud& cloud, const pp::Indices& indices, const TableFrame& table) const {
    Candidate c;
    c.indices = indices;
    const Cloud::Ptr pts = pp::extract(cloud, indices);
    c.measurement = measure(*pts, table, measure_);
    c.alternatives = views_.nearest(c.measurement, 12);
    if (!c.alternatives.empty())
      c.match = c.alternatives.front();
    else
      c.match.distance = std::numeric_limits<double>::infinity();
    return c;
  }

  // One cluster -> one or more candidates. A cluster that matches no view is parted
  // where its colour changes (touching fruit of different colours, a fruit against a
  // distractor), each part a candidate of its own, matched or not. A cluster of one
  // colour is tried as k = 2..max_split touching objects (k-means in 3D, so that a
  // fruit resting on another is split off as well as one beside it); the smallest k
  // whose parts all match wins, else it stays one unknown object.
  std::vector<Candidate> classify(const Cloud& cloud, const pp::Indices& indices,
                                  const TableFrame& table) const {
    Candidate whole = match(cloud, indices, table);
    if (whole.match.distance <= max_distance_) return {std::move(whole)};
    if (colour_split_.chromaticity_tolerance > 0) {
      const pp::Clusters parts = pp::cluster(cloud, indices, colour_split_);
      if (parts.size() > 1) {
        std::vector<Candidate> result;
        for (const auto& part : parts) result.push_back(match(cloud, part, table));
        return result;
      }
    }
    if (max_split_ < 2) return {std::move(whole)};
    std::vector<Eigen::Vector3d> xy;
    xy.reserve(indices.size());
    for (int i : indices) xy.push_back(cloud[i].getVector3fMap().cast<double>());
    for (int k = 2; k <= max_split_; ++k) {
      if (static_cast<int>(indices.size()) < k * cluster_.min_size) break;
      const std::vector<int> label = kmeans(xy, k);
      std::vector<pp::Indices> parts(static_cast<std::size_t>(k));
      for (std::size_t i = 0; i < indices.size(); ++i) parts[label[i]].push_back(indices[i]);
      std::vector<Candidate> result;
      bool all = true;
      for (const auto& part : parts) {
        if (static_cast<int>(part.size()) < cluster_.min_size) {
          all = false;
          break;
        }
        Candidate c = match(cloud, part, table);
        if (c.match.distance > max_distance_) {
          all = false;
          break;
        }
        result.push_back(std::move(c));
      }
      if (all) return result;
    }
    return {std::move(whole)};
  }

  // Deterministic k-means: farthest-point seeds, ten Lloyd rounds.
  static std::vector<int> kmeans(const std::vector<Eigen::Vector3d>& xy, int k) {
    std::vector<Eigen::Vector3d> centres{xy.front()};
    while (static_cast<int>(centres.size()) < k) {
      double best = -1;
      std::size_t arg = 0;
      for (std::size_t i = 0; i < xy.size(); ++i) {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& c : centres) d = std::min(d, (xy[i] - c).squaredNorm());
        if (d > best) best = d, arg = i;
      }
      centres.push_back(xy[arg]);
    }
    std::vector<int> label(xy.size(), 0);
    for (int round = 0; round < 10; ++round) {
      for (std::size_t i = 0; i < xy.size(); ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (int c = 0; c < k; ++c) {
          const double d = (xy[i] - centres[c]).squaredNorm();
          if (d < best) best = d, label[i] = c;
        }
      }
      std::vector<Eigen::Vector3d> sum(static_cast<std::size_t>(k), Eigen::Vector3d::Zero());
      std::vector<int> n(static_cast<std::size_t>(k), 0);
      for (std::size_t i = 0; i < xy.size(); ++i) sum[label[i]] += xy[i], ++n[label[i]];
      for (int c = 0; c < k; ++c)
        if (n[c]) centres[c] = sum[c] / n[c];
    }
    return label;
  }

  SceneObject describe(const Cloud& cloud, const Candidate& c, const TableFrame& table,
                       const Frame& frame) const {
    const Measurement& m = c.measurement;
    auto unknown = [&] { return describe_unknown(cloud, c, table); };
    SceneObject o;
    o.colour = pp::measure_colour(cloud, c.indices).word;
    if (!c.match.view || c.match.distance > max_distance_) {
      log().debug("cluster of {} points {} matches no view (distance {:.3f})", c.indices.size(),
                  o.colour, c.match.distance);
      return unknown();
    }
    const View& v = *c.match.view;
    o.extra["flatness"] = std::to_string(m.flatness);
    if (too_flat(v.model, m.flatness, table, middle(m, table))) {
      log().debug(
          "cluster of {} points flatter ({:.3f}) than the views of {} from the camera: unknown",
          c.indices.size(), m.flatness, views_.model(v.model).id);
      return unknown();
    }
    const auto& model = views_.model(v.model);
    if (log().should_log(spdlog::level::trace)) {
      std::string others;
      for (const auto& alt : c.alternatives)
        others += fmt::format(" {}@{:.2f}x{:.3f}", views_.model(alt.view->model).id,
                              alt.view->scale, alt.distance);
      log().trace("nearest views:{}", others);
    }
    log().debug(
        "cluster of {} points: height {:.3f} major {:.3f} minor {:.3f} -> {} view "
        "height {:.3f} major {:.3f} minor {:.3f} scale {:.2f}, distance {:.3f}",
        c.indices.size(), m.height, m.major, m.minor, model.id, v.measurement.height,
        v.measurement.major, v.measurement.minor, v.scale, c.match.distance);
    // Scale: the view's, refined by the measured sizes' geometric mean ratio.
    const auto& vm = v.measurement;
    double log_ratio = 0;
    int n = 0;
    for (auto [measured, viewed] : {std::pair{m.height, vm.height}, std::pair{m.major, vm.major},
                                    std::pair{m.minor, vm.minor}})
      if (measured > 0 && viewed > 0) log_ratio += std::log(measured / viewed), ++n;
    double s = std::clamp(n ? std::exp(log_ratio / n) : v.scale, min_scale_, max_scale_);

    const Eigen::Vector3d f(m.centroid.x() + s * v.centre_offset.x(),
                            m.centroid.y() + s * v.centre_offset.y(), s * v.centre_offset.z());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = m.axes * v.R_frame_model;
    // The model frame's origin: the box centre minus its scaled offset in the model frame.
    pose.translation() = m.from_frame(f, table) - pose.linear() * (s * model.box_centre);

    const bool refine = icp_mode_ == "all" || (icp_mode_ == "asymmetric" && !model.symmetric);
    Fit best{pose};
    if (refine) {
      // A nearly flat view (a banana from above) looks the same turned half a turn
      // about the vertical, but puts the box centre on the wrong side: try both, and
      // the model resting on the table both ways, and keep the best fit after ICP.
      // "Symmetric" models get the same: a carambola on its side is not symmetric
      // about the vertical.
      const Eigen::Vector3d centre = box_centre_at(v.model, pose, s);
      std::vector<Eigen::Isometry3d> starts{pose, turned(pose, centre, table.up, kPi)};
      // The model as it rests (its z up, as it was modelled on a table), its long side
      // along the cluster's, and across it: the views sample the yaw only coarsely, and
      // the visible half of a nearly round fruit (lemon, peach) spreads along no
      // reliable direction. (Trying the model's other near views instead was slower and
      // found less: docs/recognition.md.)
      const double yaw = principal_yaw(cloud, c.indices, m, table) -
                         (model.extents.y() > model.extents.x() ? kPi / 2 : 0.0);
      auto add_resting = [&](int turns) {
        for (int k = 0; k < turns; ++k) {
          Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
          p.linear() =
              m.axes * Eigen::AngleAxisd(yaw + 2 * kPi * k / turns, Eigen::Vector3d::UnitZ())
                           .toRotationMatrix();
          auto near = [&](const Eigen::Isometry3d& q) {
            return Eigen::AngleAxisd(q.linear().transpose() * p.linear()).angle() < 0.35;
          };
          if (std::any_of(starts.begin(), starts.end(), near)) continue;
          p.translation() = centre - p.linear() * (s * model.box_centre);
          starts.push_back(p);
        }
      };
      add_resting(4);
      best = best_start(cloud, c.indices, frame, table, v.model, ModelSurface::as_built, s, starts,
                        true);
      // A fit that passes but still contradicts some free space may be a pear seen
      // end-on, whose visible cap spreads along no direction: every start and the
      // resting model at finer yaws are refined, and the lowest cost wins. (A fit that
      // fails is left to the fallback: finer yaws found wrong poses that passed.)
      if (passes(best) && best.violated > clean_violation_ &&
          occluded_share(frame, c.indices) <= kFineYawsMaxOccluded) {
        add_resting(fine_yaws_);
        const Fit all = best_start(cloud, c.indices, frame, table, v.model, ModelSurface::as_built,
                                   s, starts, false);
        if (passes(all) && all.cost < best.cost) best = all;
      }
      if (passes(best))
        settle(cloud, c.indices, frame, table, v.model, ModelSurface::as_built, s, best);
      o.extra["icp_inliers"] = std::to_string(best.inliers);
      o.extra["icp_rms"] = std::to_string(best.rms);
    } else {
      best.violated = free_space_violation(frame, table, v.model, pose, s);
    }
    pose = best.pose;
    o.extra["free_space_violation"] = std::to_string(best.violated);
    if (!passes(best)) return unknown();

    name_as(o, v.model, pose, s);
    o.confidence = std::clamp(1.0 - c.match.distance / max_distance_, 0.0, 1.0);
    o.extra["match_distance"] = std::to_string(c.match.distance);
    return o;
  }

  // Where the box centre of `model` lies (robot frame) when placed at `pose` (model frame ->
  // robot frame) and scale s.
  Eigen::Vector3d box_centre_at(int model, const Eigen::Isometry3d& pose, double s) const {
    return pose * (s * views_.model(model).box_centre);
  }

  // `o` as the model `model` at `pose` (model frame -> robot frame) and scale s.
  void name_as(SceneObject& o, int model, const Eigen::Isometry3d& pose, double s) const {
    const auto& m = views_.model(model);
    o.category = m.category;
    o.name = m.name;
    o.shape = m.shape;
    o.model = m.id;
    o.extents = s * m.extents;
    o.size_class = m.size_class_of(o.extents.maxCoeff());
    o.pose.linear() = pose.linear();
    o.pose.translation() = box_centre_at(model, pose, s);
  }

  // The principal axis of points (mean, unit axis, its length between the measure's
  // percentiles), and whether it carries kMinElongation times the second's variance.
  struct Axis {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitX();
    double length = 0;
    bool elongated = false;
  };
  Axis principal_axis(const std::vector<Eigen::Vector3d>& points) const {
    Axis a;
    if (points.size() < 3) return a;
    for (const Eigen::Vector3d& p : points) a.mean += p;
    a.mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : points) cov += (p - a.mean) * (p - a.mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
    a.direction = pca.eigenvectors().col(2);
    a.elongated = pca.eigenvalues()(2) >= kMinElongation * pca.eigenvalues()(1);
    std::vector<double> along;
    along.reserve(points.size());
    for (const Eigen::Vector3d& p : points) along.push_back(a.direction.dot(p));
    std::sort(along.begin(), along.end());
    const auto at = [&](double q) {
      return along[static_cast<std::size_t>(q * static_cast<double>(along.size() - 1))];
    };
    a.length = at(1 - measure_.percentile) - at(measure_.percentile);
    return a;
  }

  // The principal axis of a model's points (model frame, scale 1).
  const Axis& model_axis(int model) const { return model_axes_[static_cast<std::size_t>(model)]; }

  // An elongated cluster that neither the views nor the fallback named (a banana
  // leaning on a fruit: no view of a model resting flat matches it, and a smooth banana
  // gives local features little to hold), fitted by each elongated model of its colour
  // word, started with the model's principal axis along the cluster's, however tilted,
  // at the size their lengths give. With the weakest evidence of all, the fit must
  // contradict almost no free space, and the camera must see most of the surface it
  // turns to it.
  std::optional<SceneObject> fit_along_axis(const Cloud& cloud, const Candidate& c,
                                            const TableFrame& table, const Frame& frame) const {
    std::vector<Eigen::Vector3d> points;
    for (int i : c.indices) points.push_back(cloud[i].getVector3fMap().cast<double>());
    const Axis seen = principal_axis(points);
    const Eigen::Vector3d up = table.up.normalized();
    if (static_cast<int>(points.size()) < cluster_.min_size || !seen.elongated ||
        std::abs(seen.direction.dot(up)) > std::sin(kMaxAxisTilt))
      return std::nullopt;
    const Eigen::Vector3d side_up = (up - up.dot(seen.direction) * seen.direction).normalized();
    const std::string colour = pp::measure_colour(cloud, c.indices).word;
    struct Start {
      double cost;
      int model;
      double s;
      Eigen::Isometry3d pose;
    };
    std::optional<Start> best;
    for (int k = 0; k < static_cast<int>(views_.library().models.size()); ++k) {
      const auto& model = views_.model(k);
      if (model.colour != colour) continue;
      const Axis& own = model_axis(k);
      const double s = seen.length / own.length;
      if (!own.elongated || s < min_scale_ || s > max_scale_) continue;
      // Model frame: its axis, the model's up made square to it; the same in the scene.
      const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d model_up = (z - z.dot(own.direction) * own.direction).normalized();
      Eigen::Matrix3d in_model;
      in_model << own.direction, model_up.cross(own.direction), model_up;
      for (double sign : {1.0, -1.0})
        for (double roll : {1.0, -1.0}) {
          const Eigen::Vector3d a = sign * seen.direction, u = roll * side_up;
          Eigen::Matrix3d in_scene;
          in_scene << a, u.cross(a), u;
          Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
          pose.linear() = in_scene * in_model.transpose();
          pose.translation() = seen.mean - pose.linear() * (s * own.mean);
          Eigen::Isometry3d screened;
          const double cost =
              screened_cost(cloud, c.indices, frame, table, k, leaning_, pose, s, screened);
          if (!best || cost < best->cost) best = Start{cost, k, s, screened};
        }
    }
    if (!best) return std::nullopt;
    Fit f = fit(cloud, c.indices, frame, table, best->model, leaning_, best->pose, best->s);
    // The length misses what the table cut off the lower end: the size as the fallback's.
    if (fallback_rescale_ > 0)
      if (const auto resized = rescaled(cloud, c.indices, frame, table, best->model, leaning_,
                                        f.pose, best->s, fallback_rescale_))
        f = resized->fit, best->s = resized->scale;
    const double covered = seen_surface(frame, best->model, leaning_, f.pose, best->s).covered;
    log().debug(
        "cluster of {} points fitted along its axis by {}: inliers {:.3f}, rms {:.4f}, "
        "violation {:.3f}, coverage {:.3f}",
        c.indices.size(), views_.model(best->model).id, f.inliers, f.rms, f.violated, covered);
    if (!passes(f) || f.violated > kAxisMaxViolation || covered < kAxisMinCoverage ||
        too_flat(best->model, c.measurement.flatness, table, middle(c.measurement, table)))
      return std::nullopt;
    SceneObject o;
    o.colour = colour;
    name_as(o, best->model, f.pose, best->s);
    o.confidence = 1.0 - std::min(1.0, best->cost / icp_.max_distance);
    o.extra["recognised_by"] = "axis";
    o.extra["icp_inliers"] = std::to_string(f.inliers);
    o.extra["icp_rms"] = std::to_string(f.rms);
    o.extra["free_space_violation"] = std::to_string(f.violated);
    o.extra["coverage"] = std::to_string(covered);
    return o;
  }

  // A cluster the fallback names nothing in (a smooth lemon against a box, half a
  // carambola in a pile: too few local features for it). Seeds are spread over the
  // cluster, `seed_spacing` apart; each model of the colour seen around a seed is started
  // there, its centre pushed from the seed away from the camera by half its middle extent,
  // resting at four yaws (two when symmetric; eight when elongated, whose axis a seed does
  // not give: a banana beside another fruit or banana, which the axis fit does not take, as
  // the cluster is not elongated), and screened on the cluster's points
  // around it. Each model's best-screened starts are fitted and sized like the
  // fallback's objects, and of those that pass, the one that explains the most points
  // wins (a lemon fits a patch of a peach about as well as the peach does, but explains
  // less of it). Evidence this weak must also pass the axis fit's free-space bound, the
  // fit's own points must cover kSeedMinCoverage of the surface the model turns to the
  // camera (a lemon fitted to a carambola's fringe has that surface seen, but on the
  // carambola's points), and its outline must end (continued_share): a fruit model
  // fitted to a patch of a can, a mug or a larger fruit has that surface going on past
  // it. At most one object: what it leaves is clustered and recognised again.
  std::optional<SceneObject> fit_from_seeds(const Cloud& cloud, const Candidate& c,
                                            const TableFrame& table, const Frame& frame,
                                            std::vector<Placement>& placed) const {
    if (static_cast<int>(c.indices.size()) < cluster_.min_size) return std::nullopt;
    // One seed per occupied cell of a `seed_spacing` grid: the mean of its points.
    std::map<std::array<long, 3>, std::vector<int>> cells;
    for (int i : c.indices) {
      const Eigen::Vector3f q = cloud[i].getVector3fMap() / static_cast<float>(seed_spacing_);
      cells[{std::lround(std::floor(q.x())), std::lround(std::floor(q.y())),
             std::lround(std::floor(q.z()))}]
          .push_back(i);
    }
    struct Start {
      double cost;
      int model;
      Eigen::Isometry3d pose;
      pp::Indices local;
    };
    std::vector<Start> starts;
    const double around2 = std::pow(seed_spacing_, 2);
    for (const auto& [cell, members] : cells) {
      if (static_cast<int>(members.size()) < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i : members) mean += cloud[i].getVector3fMap().cast<double>();
      mean /= static_cast<double>(members.size());
      pp::Indices nearby;
      for (int i : c.indices)
        if ((cloud[i].getVector3fMap().cast<double>() - mean).squaredNorm() <= around2)
          nearby.push_back(i);
      const std::string colour = pp::measure_colour(cloud, nearby).word;
      const Eigen::Vector3d ray = (mean - table.camera).normalized();
      for (int k = 0; k < static_cast<int>(views_.library().models.size()); ++k) {
        const auto& model = views_.model(k);
        if (model.colour != colour) continue;
        Eigen::Vector3d sorted = model.extents;
        std::sort(sorted.data(), sorted.data() + 3);
        const Eigen::Vector3d centre = mean + 0.5 * sorted(1) * ray;
        const double reach2 = std::pow(0.5 * model.extents.norm() + explain_distance_, 2);
        pp::Indices local;
        for (int i : c.indices)
          if ((cloud[i].getVector3fMap().cast<double>() - centre).squaredNorm() <= reach2)
            local.push_back(i);
        if (static_cast<int>(local.size()) < cluster_.min_size) continue;
        const int yaws = model.symmetric ? 2 : model_axis(k).elongated ? 8 : 4;
        for (int y = 0; y < yaws; ++y) {
          Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
          pose.linear() =
              c.measurement.axes *
              Eigen::AngleAxisd(2 * kPi * y / yaws, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          pose.translation() = centre - pose.linear() * model.box_centre;
          Eigen::Isometry3d screened;
          const double cost =
              screened_cost(cloud, local, frame, table, k, leaning_, pose, 1.0, screened);
          starts.push_back({cost, k, screened, local});
        }
      }
    }
    std::stable_sort(starts.begin(), starts.end(),
                     [](const Start& a, const Start& b) { return a.cost < b.cost; });
    struct Found {
      std::size_t explained;
      SceneObject object;
      Placement placement;
    };
    std::optional<Found> best;
    std::vector<int> tried(views_.library().models.size(), 0);
    for (const Start& st : starts) {
      if (tried[static_cast<std::size_t>(st.model)]++ >= kSeedFitsPerModel) continue;
      const Fit f = fit(cloud, st.local, frame, table, st.model, leaning_, st.pose, 1.0);
      if (!passes(f) || (fallback_max_rmse_ > 0 && f.rms > fallback_max_rmse_) ||
          (fallback_max_free_space_ > 0 && f.violated > fallback_max_free_space_) ||
          too_flat(st.model, flatness(*pp::extract(cloud, st.local)), table,
                   box_centre_at(st.model, f.pose, 1.0)))
        continue;
      double s = 1.0;
      Fit sized = f;
      auto near_to = [&](const Placement& at) {
        const std::vector<std::vector<float>> dist2{squared_distances_m(cloud, c.indices, at)};
        return nearest_to(c.indices, dist2, 0, dist2[0]);
      };
      const pp::Indices near = near_to({st.model, f.pose, 1.0});
      if (static_cast<int>(near.size()) < cluster_.min_size) continue;
      if (fallback_rescale_ > 0)
        if (const auto resized = rescaled(cloud, near, frame, table, st.model,
                                          ModelSurface::as_built, f.pose, 1.0, fallback_rescale_))
          sized = resized->fit, s = resized->scale;
      if (const auto refit = refitted(cloud, near, frame, table, st.model, sized.pose, s))
        sized = refit->fit, s = refit->scale;
      if (sunk_into_table(table, {st.model, sized.pose, s})) continue;
      const auto& m = views_.model(st.model);
      const pp::Indices explained = near_to({st.model, sized.pose, s});
      const double continued = continued_share(frame, cloud, table, explained);
      log().debug(
          "seeded {} at scale {:.3f}: inliers {:.3f}, rms {:.4f}, violation {:.3f}, explains "
          "{} points, outline continued {:.3f}",
          m.id, s, sized.inliers, sized.rms, sized.violated, explained.size(), continued);
      const std::unordered_set<int> own(explained.begin(), explained.end());
      const double covered = seen_surface(frame, st.model, leaning_, sized.pose, s, &own).covered;
      // A banana's pose rests on more of it than a round fruit's: it is held to the axis
      // fit's coverage, and its long side may lie against more neighbours.
      const bool elongated = model_axis(st.model).elongated;
      const double max_continued = elongated ? seed_max_continued_elongated_ : seed_max_continued_;
      if (continued > max_continued || sized.violated > kAxisMaxViolation ||
          covered < (elongated ? kAxisMinCoverage : kSeedMinCoverage) ||
          (best && best->explained >= explained.size()))
        continue;
      const double flat = seed_max_flat_excess_ > 0
                              ? flat_excess(cloud, explained, table, {st.model, sized.pose, s})
                              : 0.0;
      if (flat > seed_max_flat_excess_) {
        log().debug("seeded {}: its points lie {:.3f} more on one plane than the model's", m.id,
                    flat);
        continue;
      }
      SceneObject o;
      o.colour = pp::measure_colour(cloud, explained).word;
      name_as(o, st.model, sized.pose, s);
      o.confidence = 1.0 - std::min(1.0, sized.cost / icp_.max_distance);
      o.extra["recognised_by"] = "seeds";
      o.extra["icp_inliers"] = std::to_string(sized.inliers);
      o.extra["icp_rms"] = std::to_string(sized.rms);
      o.extra["free_space_violation"] = std::to_string(sized.violated);
      o.extra["outline_continued"] = std::to_string(continued);
      o.extra["coverage"] = std::to_string(covered);
      o.extra["flat_excess"] = std::to_string(flat);
      best = Found{explained.size(), std::move(o), {st.model, sized.pose, s}};
    }
    if (!best) return std::nullopt;
    placed.push_back(best->placement);
    return std::move(best->object);
  }

  // A cluster no model explains: its measured colour, extents and centre.
  static SceneObject describe_unknown(const Cloud& cloud, const Candidate& c,
                                      const TableFrame& table) {
    const Measurement& m = c.measurement;
    SceneObject o;
    o.category = "unknown";
    o.name = "unknown";
    o.colour = pp::measure_colour(cloud, c.indices).word;
    o.extents = Eigen::Vector3d(m.major, m.minor, m.height);
    o.pose.translation() = middle(m, table);
    o.confidence = 0.0;
    return o;
  }

  // The local-feature pipeline on one cluster's points alone (no crop, no plane, one
  // region): it fits several models to a pile where one view cannot describe it. Its
  // detections pass the same free-space check as the views' fits.
  Status configure_fallback(const std::string& kind, double min_support, double icp_distance,
                            const Context& ctx) {
    fallback_.reset();
    if (kind == "none") return {};
    namespace lf = sortcell::localfeatures;
    lf::Options o;
    o.descriptor = kind == "fpfh" ? lf::DescriptorKind::Fpfh : lf::DescriptorKind::ColorShot;
    o.crop_to_table = false;
    o.remove_plane = false;
    o.cluster_tolerance = 0;
    o.cluster_min_points = cluster_.min_size;
    o.estimate_scale = true;
    o.max_instances = 8;  // a row of touching fruit holds more than a pile's four
    o.min_support = min_support;
    o.min_visible = fallback_min_visible_;
    // In a pile the neighbours' surfaces lie within the pipeline's 12 mm reach and pull
    // its refinement off the fruit (a good coarse fit ended explaining nothing).
    o.icp_max_distance = icp_distance;
    o.min_scale = min_scale_;
    o.max_scale = max_scale_;
    std::vector<lf::Model> models;
    for (const auto& m : views_.library().models) models.push_back({m.id, m.cloud});
    const auto t0 = Clock::now();
    auto pipeline = lf::Pipeline::create(o, std::move(models), ctx.cache_dir, ctx.logger);
    if (!pipeline) return make_error("fallback " + kind + ": " + pipeline.message());
    fallback_ = std::move(*pipeline);
    log().info("fallback {} ready in {:.0f} ms", kind, ms_since(t0));
    return {};
  }

  std::vector<SceneObject> recognise_locally(const Cloud& cloud, const Candidate& c,
                                             const TableFrame& table, const Frame& frame,
                                             std::vector<Placement>& placed) const {
    const Cloud::Ptr region = pp::extract(cloud, c.indices);
    auto out = fallback_->run(*region, table.camera, cell_);
    if (!out) {
      log().warn("fallback on a cluster of {} points: {}", c.indices.size(), out.message());
      return {};
    }
    // Each cluster point's squared distance (m^2) to each detection's surface: a point
    // belongs to the detection it lies nearest, so that one fruit's size is not chosen on
    // its neighbour's points.
    std::vector<std::vector<float>> dist2;
    if (fallback_rescale_ > 0 || fallback_refit_)
      for (const auto& d : out->detections)
        dist2.push_back(
            squared_distances_m(cloud, c.indices, {static_cast<int>(d.model), d.pose, d.scale}));
    std::vector<SceneObject> objects;
    for (std::size_t i = 0; i < out->detections.size(); ++i) {
      const auto& d = out->detections[i];
      const int model = static_cast<int>(d.model);
      double violation = free_space_violation(frame, table, model, d.pose, d.scale);
      // Its rmse is over the points within the pipeline's verify distance: the same
      // residual test as the views' fits, on that shorter reach.
      const double flat = d.support_points ? flatness(*d.support_points) : 1.0;
      // Refused by free space alone, the object may be the right fruit at a wrong pose (a
      // leaning banana): the refit, when it passes, decides.
      const bool space_refused = !passes(1.0, violation, 0.0);
      // The pipeline sees only the cluster, so the part of a fruit a neighbour in front
      // hides counts as unseen. Seen this little, a round fruit's cap still pins its
      // centre; a pear's or banana's pose it does not (slivers of pears sat 2 cm off).
      const bool partly_seen = d.visible < kFullySeen;
      if ((space_refused && !fallback_refit_) || (partly_seen && !views_.model(model).symmetric) ||
          (fallback_max_rmse_ > 0 && d.rmse > fallback_max_rmse_) ||
          too_flat(model, flat, table, box_centre_at(model, d.pose, d.scale)) ||
          d.colour < fallback_min_colour_) {
        log().debug(
            "fallback's {} refused: free-space violation {:.3f}, rmse {:.4f}, flatness {:.3f}, "
            "colour {:.2f}, seen {:.2f}",
            views_.model(model).id, violation, d.rmse, flat, d.colour, d.visible);
        continue;
      }
      const pp::Indices near =
          dist2.empty() ? pp::Indices{} : nearest_to(c.indices, dist2, i, dist2[i]);
      // The fallback's similarity ICP pulls the model only towards the points it sees, so
      // a model too large is never shrunk: its size is chosen again by free space, on the
      // points near it.
      sortcell::localfeatures::Detection sized = d;
      auto take = [&](const SizedFit& r) {
        sized.pose = r.fit.pose, sized.scale = r.scale, violation = r.fit.violated;
      };
      if (fallback_rescale_ > 0)
        if (const auto resized = rescaled(cloud, near, frame, table, model, ModelSurface::as_built,
                                          d.pose, d.scale, fallback_rescale_))
          take(*resized);
      bool refit_passed = false;
      if (fallback_refit_)
        if (const auto refit = refitted(cloud, near, frame, table, model, sized.pose, sized.scale))
          take(*refit), refit_passed = true;
      // Points taken near the fallback's pose stop short of the ends of a fruit it placed
      // off or too small: they are taken again from where the refit put it, and the object
      // is sized and refitted once more on them, kept when that refit passes.
      if (refit_passed && fallback_rescale_ > 0 && fallback_second_rescale_ > 0) {
        const pp::Indices again =
            nearest_to(c.indices, dist2, i,
                       squared_distances_m(cloud, c.indices, {model, sized.pose, sized.scale}));
        SizedFit start{{sized.pose}, sized.scale};
        if (const auto resized = rescaled(cloud, again, frame, table, model, ModelSurface::as_built,
                                          sized.pose, sized.scale, fallback_second_rescale_))
          start = *resized;
        if (const auto refit =
                refitted(cloud, again, frame, table, model, start.fit.pose, start.scale))
          take(*refit);
      }
      if ((space_refused && !refit_passed) ||
          (fallback_max_free_space_ > 0 && violation > fallback_max_free_space_)) {
        log().debug("fallback's {} refused: free-space violation {:.3f} at its size",
                    views_.model(model).id, violation);
        continue;
      }
      // What the pipeline did not see of a partly seen fruit must be hidden by something
      // in front, not seen past.
      if (partly_seen && max_overhang_ > 0) {
        const double overhang =
            seen_surface(frame, model, ModelSurface::as_built, sized.pose, sized.scale).overhang;
        if (overhang > max_overhang_) {
          log().debug("fallback's {} refused: seen {:.2f} by the pipeline, {:.3f} seen past",
                      views_.model(model).id, d.visible, overhang);
          continue;
        }
      }
      const auto& m = views_.model(model);
      if (sunk_into_table(table, {model, sized.pose, sized.scale})) continue;
      SceneObject o = sortcell::localfeatures::to_scene_object(sized, m);
      o.extra["free_space_violation"] = std::to_string(violation);
      o.extra["flatness"] = std::to_string(flat);
      o.extra["colour_agreement"] = std::to_string(d.colour);
      o.extra["recognised_by"] = "fallback";
      objects.push_back(std::move(o));
      placed.push_back({model, sized.pose, sized.scale});
    }
    return objects;
  }

  // A cluster the views left unknown: the fallback's objects, then what they leave
  // unexplained. The fallback takes one object at a time and stops at the first
  // that fails its checks (and one refused here by free space still claimed its
  // points there), so a fruit beside those found is often left over; once the found
  // objects' points are removed it is a cluster of its own, which the views (or the
  // fallback, on these points alone) can name. Never empty: what nothing explains
  // is one unknown object.
  std::vector<SceneObject> explain(const Cloud& cloud, const Candidate& c, const TableFrame& table,
                                   const Frame& frame, int round) const {
    log().debug("fallback on a cluster of {} points (round {})", c.indices.size(), round);
    std::vector<Placement> placed;
    std::vector<SceneObject> objects = recognise_locally(cloud, c, table, frame, placed);
    if (objects.empty()) {
      if (axis_fit_)
        if (auto o = fit_along_axis(cloud, c, table, frame)) return {std::move(*o)};
      if (seed_spacing_ > 0)
        if (auto o = fit_from_seeds(cloud, c, table, frame, placed))
          objects.push_back(std::move(*o));
    }
    if (objects.empty()) return {describe_unknown(cloud, c, table)};
    if (round >= explain_rounds_) return objects;
    for (const auto& part : pp::cluster(cloud, unexplained(cloud, c.indices, placed), cluster_)) {
      const Candidate rest = match(cloud, part, table);
      SceneObject o = describe(cloud, rest, table, frame);
      if (o.name != "unknown") {
        o.extra["recognised_by"] = "explain";
        objects.push_back(std::move(o));
        continue;
      }
      for (auto& more : explain(cloud, rest, table, frame, round + 1))
        objects.push_back(std::move(more));
    }
    return objects;
  }

  // The points farther than `explain_distance` from every placed model's surface.
  pp::Indices unexplained(const Cloud& cloud, const pp::Indices& indices,
                          const std::vector<Placement>& placed) const {
    std::vector<bool> explained(indices.size(), false);
    for (const Placement& p : placed) {
      const std::vector<float> d2 = squared_distances(cloud, indices, p);
      const double max2 = std::pow(explain_distance_ / p.scale, 2);
      for (std::size_t k = 0; k < indices.size(); ++k) explained[k] = explained[k] || d2[k] <= max2;
    }
    pp::Indices rest;
    for (std::size_t k = 0; k < indices.size(); ++k)
      if (!explained[k]) rest.push_back(indices[k]);
    return rest;
  }

  // Squared distance (model units) from each point to the placed model's surface.
  std::vector<float> squared_distances(const Cloud& cloud, const pp::Indices& indices,
                                       const Placement& p) const {
    const Eigen::Isometry3d to_model = p.pose.inverse();
    std::vector<float> queries;
    queries.reserve(3 * indices.size());
    for (int i : indices) {
      const Eigen::Vector3f q =
          ((to_model * cloud[i].getVector3fMap().cast<double>()) / p.scale).cast<float>();
      queries.insert(queries.end(), {q.x(), q.y(), q.z()});
    }
    return views_.aligner(p.model, ModelSurface::as_built).squared_distances(std::move(queries));
  }

  // Whether the placed model's box centre lies less than `fallback_min_centre_height` of
  // its smallest extent above the table: a strawberry fitted to the rim of a flat red
  // disc sits half in the table.
  bool sunk_into_table(const TableFrame& table, const Placement& p) const {
    const auto& m = views_.model(p.model);
    const double centre_height = table.height(box_centre_at(p.model, p.pose, p.scale));
    if (centre_height >= fallback_min_centre_height_ * p.scale * m.extents.minCoeff()) return false;
    log().debug("{} refused: its centre {:.4f} m above the table, sunk into it", m.id,
                centre_height);
    return true;
  }

  // The height above the table of the lowest point of `model` (its filled surface) at
  // pose, scale s.
  double lowest_height(const TableFrame& table, int model, const Eigen::Isometry3d& pose,
                       double s) const {
    const Cloud& surface = views_.cloud(model, ModelSurface::whole);
    const std::size_t step = std::max<std::size_t>(1, surface.size() / kFreeSpaceSamples);
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < surface.size(); i += step)
      lowest =
          std::min(lowest, table.height(pose * (s * surface[i].getVector3fMap().cast<double>())));
    return lowest;
  }

  // The same in m^2.
  std::vector<float> squared_distances_m(const Cloud& cloud, const pp::Indices& indices,
                                         const Placement& p) const {
    std::vector<float> dist2 = squared_distances(cloud, indices, p);
    for (float& x : dist2) x *= static_cast<float>(p.scale * p.scale);
    return dist2;
  }

  // The points of `indices` within `explain_distance` of detection i, whose squared
  // distances (m^2) are `own`, and no nearer another detection (`dist2`).
  pp::Indices nearest_to(const pp::Indices& indices, const std::vector<std::vector<float>>& dist2,
                         std::size_t i, const std::vector<float>& own) const {
    const float max2 = static_cast<float>(explain_distance_ * explain_distance_);
    pp::Indices near;
    for (std::size_t k = 0; k < indices.size(); ++k) {
      bool nearest = own[k] <= max2;
      for (std::size_t j = 0; j < dist2.size() && nearest; ++j)
        nearest = j == i || dist2[j][k] >= own[k];
      if (nearest) near.push_back(indices[k]);
    }
    return near;
  }

  // Two solid objects cannot share space: a named object whose centre lies inside an
  // earlier one's inscribed ball (half its smallest extent) or the reverse is a second
  // explanation of the same fruit (a leftover fringe fitted by a small model, a fruit
  // seen as two clusters) and is dropped. Objects come in a fixed order (clusters by
  // size; the views' before the fallback's), so the result is deterministic.
  void drop_interpenetrating(std::vector<SceneObject>& objects) const {
    std::vector<SceneObject> kept;
    for (auto& o : objects) {
      const bool inside =
          o.name != "unknown" && std::any_of(kept.begin(), kept.end(), [&](const SceneObject& k) {
            const double r = 0.5 * std::min(k.extents.minCoeff(), o.extents.minCoeff());
            return k.name != "unknown" && (k.pose.translation() - o.pose.translation()).norm() < r;
          });
      if (inside) {
        log().debug("{} at ({:.3f}, {:.3f}, {:.3f}) inside an earlier object: dropped", o.name,
                    o.pose.translation().x(), o.pose.translation().y(), o.pose.translation().z());
        continue;
      }
      kept.push_back(std::move(o));
    }
    objects = std::move(kept);
  }

  // The direction (in the measurement's lateral-depth plane) of the cluster's longest
  // horizontal spread, as an angle from the lateral axis.
  static double principal_yaw(const Cloud& cloud, const pp::Indices& indices, const Measurement& m,
                              const TableFrame& table) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> xy;
    xy.reserve(indices.size());
    for (int i : indices) {
      xy.push_back(m.to_frame(cloud[i].getVector3fMap().cast<double>(), table).head<2>());
      mean += xy.back();
    }
    if (xy.empty()) return 0.0;
    mean /= static_cast<double>(xy.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& q : xy) cov += (q - mean) * (q - mean).transpose();
    const Eigen::Vector2d major =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
    return std::atan2(major.y(), major.x());
  }

  // A fitted pose with the figures its checks read: the share of the cluster's points
  // near the model, its contradicted share of model points, the inliers' RMS (m). A
  // fruit model fitted to a fruit leaves about the sensor's noise in `rms`; fitted to a
  // box or a can, whose faces and edges it cannot follow, its inliers spread over the
  // whole correspondence distance.
  struct Fit {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    double inliers = 1.0, violated = 0.0, rms = 0.0;
    double cost = 0.0;  // the screening cost after the full ICP (m)
  };

  // Screen the starts with a short ICP on few points, then refine them fully in the
  // order of their screened cost: the truncated mean distance of the cluster to the model
  // plus the model's free-space violation, each contradicted model point counted like an
  // outlier (a banana the wrong way round can fit its visible points about as well, but
  // puts matter where the camera sees the table). With `first`, the first fit that passes
  // the checks wins (the short screening fit can rank a wrong way round first); else
  // every start is refined and the passing fit of lowest cost wins. When all fail, the
  // best-screened one's failure is returned. `starts` is not empty.
  Fit best_start(const Cloud& cloud, const pp::Indices& indices, const Frame& frame,
                 const TableFrame& table, int model, ModelSurface surface, double s,
                 const std::vector<Eigen::Isometry3d>& starts, bool first) const {
    std::vector<std::pair<double, Eigen::Isometry3d>> ranked;  // screened cost, pose
    for (const auto& start : starts) {
      IcpResult r;
      const Eigen::Isometry3d screened = screen(cloud, indices, model, surface, start, s, r);
      ranked.emplace_back(
          r.cost + icp_.max_distance * free_space_violation(frame, table, model, screened, s,
                                                            kScreenFreeSpaceSamples),
          screened);
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Fit best;
    for (std::size_t k = 0; k < ranked.size(); ++k) {
      const Fit f = fit(cloud, indices, frame, table, model, surface, ranked[k].second, s);
      log().debug(
          "start {} of {} (screened {:.4f}): inliers {:.3f}, free-space violation {:.3f}, "
          "cost {:.4f}",
          k + 1, ranked.size(), ranked[k].first, f.inliers, f.violated, f.cost);
      if (k == 0 || (passes(f) && (!passes(best) || f.cost < best.cost))) best = f;
      if (first && passes(best)) break;
    }
    return best;
  }

  // The short screening ICP: `icp_screen_iterations` on half of `icp_points`.
  Eigen::Isometry3d screen(const Cloud& cloud, const pp::Indices& indices, int model,
                           ModelSurface surface, const Eigen::Isometry3d& start, double s,
                           IcpResult& r) const {
    return refine_pose(cloud, indices, model, surface, start, s, icp_points_ / 2,
                       screen_iterations_, r);
  }

  // A start screened: the short ICP on half the points from `start` (its end in
  // `screened`), then its cost (m): the truncated mean distance plus `icp_max_distance`
  // per contradicted share of free space, read on few model points.
  double screened_cost(const Cloud& cloud, const pp::Indices& indices, const Frame& frame,
                       const TableFrame& table, int model, ModelSurface surface,
                       const Eigen::Isometry3d& start, double s,
                       Eigen::Isometry3d& screened) const {
    IcpResult r;
    screened = screen(cloud, indices, model, surface, start, s, r);
    const double violated =
        free_space_violation(frame, table, model, screened, s, kScreenFreeSpaceSamples);
    log().trace("{} at scale {:.3f}: cost {:.5f}, violation {:.3f}", views_.model(model).id, s,
                s * r.cost, violated);
    return s * r.cost + icp_.max_distance * violated;  // r.cost is in model units
  }

  // The full ICP from `start` (turning only about `axis` when given), then the
  // free-space check of where it ends.
  Fit fit(const Cloud& cloud, const pp::Indices& indices, const Frame& frame,
          const TableFrame& table, int model, ModelSurface surface, const Eigen::Isometry3d& start,
          double s, const Eigen::Vector3d& axis = Eigen::Vector3d::Zero()) const {
    IcpResult r;
    Fit f;
    f.pose = refine_pose(cloud, indices, model, surface, start, s, icp_points_, icp_.iterations, r,
                         axis);
    f.inliers = r.inlier_fraction, f.rms = s * r.rms;
    f.violated = free_space_violation(frame, table, model, f.pose, s);
    f.cost = s * r.cost + icp_.max_distance * f.violated;
    return f;
  }

  // The pose of a model fitted at scale s, at `scale` instead with its point `kept`
  // (model frame, scale 1) where it was.
  static Eigen::Isometry3d at_scale(const Eigen::Isometry3d& fitted, double s, double scale,
                                    const Eigen::Vector3d& kept) {
    Eigen::Isometry3d pose = fitted;
    pose.translation() = fitted * (s * kept) - fitted.linear() * (scale * kept);
    return pose;
  }

  // A fit's size from free space: a model too large overhangs where the camera sees
  // past it, one too small leaves the ends of its points unexplained. Sizes within
  // `reach` of s in steps of 5 % (the box centre kept) are screened like the ICP starts
  // and the best is refined: that fit, when it is at another size and passes. With
  // `grow_from_ends`, a model that is not symmetric is also grown with either end of its
  // principal axis kept: a banana fitted short of a hidden end grows towards it, where
  // growing about its centre would push the other end over the table the camera sees.
  struct SizedFit {
    Fit fit;
    double scale = 1.0;
  };
  std::optional<SizedFit> rescaled(const Cloud& cloud, const pp::Indices& indices,
                                   const Frame& frame, const TableFrame& table, int model,
                                   ModelSurface surface, const Eigen::Isometry3d& fitted, double s,
                                   double reach) const {
    if (static_cast<int>(indices.size()) < cluster_.min_size) return std::nullopt;
    const int steps = static_cast<int>(std::lround(reach / kSizeStep));
    double best_cost = std::numeric_limits<double>::infinity(), best_scale = s;
    Eigen::Isometry3d best_screened, pose;
    // The model points (scale 1) a size keeps where they are.
    std::vector<Eigen::Vector3d> kept{views_.model(model).box_centre};
    const Axis& own = model_axis(model);
    if (grow_from_ends_ && !views_.model(model).symmetric)
      for (double end : {-0.5, 0.5}) kept.push_back(own.mean + end * own.length * own.direction);
    for (int k = -steps; k <= steps; ++k) {
      const double scale = std::clamp(s * (1 + k * kSizeStep), min_scale_, max_scale_);
      for (std::size_t i = 0; i < (scale > s ? kept.size() : 1); ++i) {
        const double cost = screened_cost(cloud, indices, frame, table, model, surface,
                                          at_scale(fitted, s, scale, kept[i]), scale, pose);
        if (cost < best_cost) best_cost = cost, best_scale = scale, best_screened = pose;
      }
    }
    if (best_scale == s) return std::nullopt;
    const Fit f = fit(cloud, indices, frame, table, model, surface, best_screened, best_scale);
    log().debug(
        "{} at scale {:.3f} instead of {:.3f}: inliers {:.3f}, rms {:.4f}, violation {:.3f}",
        views_.model(model).id, best_scale, s, f.inliers, f.rms, f.violated);
    if (!passes(f)) return std::nullopt;
    return SizedFit{f, best_scale};
  }

  // A fit the camera sees past is too large: the largest size below s, in 5 % steps to
  // `fallback_rescale` below it (the box centre kept), at which the screened fit is seen
  // past on at most `max_overhang`; that fit refined, when it passes.
  std::optional<SizedFit> shrunk(const Cloud& cloud, const pp::Indices& indices, const Frame& frame,
                                 const TableFrame& table, int model, ModelSurface surface,
                                 const Eigen::Isometry3d& fitted, double s) const {
    const int steps = static_cast<int>(std::lround(fallback_rescale_ / kSizeStep));
    for (int k = 1; k <= steps; ++k) {
      const double scale = s * (1 - k * kSizeStep);
      if (scale < min_scale_) break;
      IcpResult r;
      const Eigen::Isometry3d pose =
          screen(cloud, indices, model, surface,
                 at_scale(fitted, s, scale, views_.model(model).box_centre), scale, r);
      if (seen_surface(frame, model, surface, pose, scale).overhang > max_overhang_) continue;
      const Fit f = fit(cloud, indices, frame, table, model, surface, pose, scale);
      if (!passes(f)) return std::nullopt;
      return SizedFit{f, scale};
    }
    return std::nullopt;
  }

  // A passing fit stood on the table (rest_on_table); then, when the camera sees past
  // it, it is too large (a cluster that takes in a neighbour's points measures large):
  // it is shrunk until the camera does not see past it, kept when it explains the
  // points about as well, and stood on the table again.
  void settle(const Cloud& cloud, const pp::Indices& indices, const Frame& frame,
              const TableFrame& table, int model, ModelSurface surface, double& s,
              Fit& best) const {
    rest_on_table(cloud, indices, frame, table, model, surface, s, best);
    if (max_overhang_ <= 0) return;
    const double overhang = seen_surface(frame, model, surface, best.pose, s).overhang;
    if (overhang <= max_overhang_) return;
    const auto resized = shrunk(cloud, indices, frame, table, model, surface, best.pose, s);
    if (!resized || resized->fit.rms > kShrunkRmsTolerance * best.rms) return;
    log().debug("overhang {:.3f}: {} resized from {:.3f} to {:.3f}", overhang,
                views_.model(model).id, s, resized->scale);
    best = resized->fit, s = resized->scale;
    rest_on_table(cloud, indices, frame, table, model, surface, s, best);
  }

  // A fallback object fitted again as the views' fits are. The fallback's ICP reaches
  // only `fallback_icp_distance` and turns a pear whose neck it took for its body by a
  // quarter or half turn; the ICP here reaches `icp_max_distance` on the points nearest
  // the object, from its pose and (asymmetric models) that pose turned about the
  // vertical (and, elongated ones, dropped onto the table), and the passing fit of lowest
  // cost is settled. Empty when none passes.
  std::optional<SizedFit> refitted(const Cloud& cloud, const pp::Indices& indices,
                                   const Frame& frame, const TableFrame& table, int model,
                                   const Eigen::Isometry3d& pose, double s) const {
    if (static_cast<int>(indices.size()) < cluster_.min_size) return std::nullopt;
    std::vector<Eigen::Isometry3d> starts{pose};
    if (!views_.model(model).symmetric) {
      const Eigen::Vector3d centre = box_centre_at(model, pose, s);
      for (double angle : {kPi, kPi / 2, -kPi / 2})
        starts.push_back(turned(pose, centre, table.up, angle));
      // An elongated fruit the pipeline raised above the table (a banana in a pile) is
      // also started resting on it, turned each way. (Round and pear-shaped fruit lost
      // more than they gained so: docs/recognition-history.md, session 22.)
      const double clearance = fallback_drop_ > 0 && model_axis(model).elongated
                                   ? lowest_height(table, model, pose, s)
                                   : 0.0;
      if (clearance > fallback_drop_)
        for (std::size_t i = 0, n = starts.size(); i < n; ++i) {
          Eigen::Isometry3d dropped = starts[i];
          dropped.translation() -= clearance * table.up.normalized();
          starts.push_back(dropped);
        }
    }
    Fit f = best_start(cloud, indices, frame, table, model, leaning_, s, starts, false);
    if (!passes(f)) return std::nullopt;
    settle(cloud, indices, frame, table, model, leaning_, s, f);
    return SizedFit{f, s};
  }

  // Where a measured cluster stands (robot frame): its centroid at half its height.
  static Eigen::Vector3d middle(const Measurement& m, const TableFrame& table) {
    return m.from_frame({m.centroid.x(), m.centroid.y(), m.height / 2}, table);
  }

  // Points at `at` (robot frame) flatter than `min_flatness_ratio` times the model's
  // flattest view are not that model: a disc or a box face that a round model's cap
  // fits. The views compared are those seen from about the camera's elevation over the
  // object: an apple seen from straight above shows a shallow cap (flatness 0.16) that a
  // camera 45 deg up never sees (0.24 or more), and a disc leaning on a pile reads 0.16.
  bool too_flat(int model, double flatness, const TableFrame& table,
                const Eigen::Vector3d& at) const {
    if (min_flatness_ratio_ <= 0) return false;
    const double flattest =
        views_.flattest_view(model, table.camera_elevation(at), flatness_window_);
    return std::isfinite(flattest) && flatness < min_flatness_ratio_ * flattest;
  }

  bool passes(const Fit& f) const { return passes(f.inliers, f.violated, f.rms); }
  bool passes(double icp_inliers, double free_space_violation, double rms) const {
    return icp_inliers >= icp_min_inliers_ && !(icp_max_rms_ > 0 && rms > rms_bound_) &&
           !(max_free_space_violation_ > 0 && free_space_violation > max_free_space_violation_);
  }

  // Whether the frame keeps its image grid (organised, the intrinsics' size), which the
  // free-space and coverage tests read.
  static bool has_image_grid(const Frame& frame) {
    const auto& k = frame.camera.intrinsics;
    const Cloud& image = *frame.cloud;
    return image.height > 1 && static_cast<int>(image.width) == k.width &&
           static_cast<int>(image.height) == k.height;
  }

  // A point in the camera frame seen in the image: its pixel, the radius in pixels of
  // `margin` (m) at its depth, and the depth. None behind the camera or where that
  // neighbourhood leaves the image.
  struct Pixel {
    int u, v, r;
    double depth;
  };
  static std::optional<Pixel> pixel_of(const Frame& frame, const Eigen::Vector3d& q,
                                       double margin) {
    if (!(q.z() > 0)) return std::nullopt;
    const auto& k = frame.camera.intrinsics;
    // floor(x + 0.5): lround's answer wherever the pixel can be in the image, without
    // its library call (this runs for every point of every fitted model).
    const auto u = static_cast<long>(std::floor(k.fx * q.x() / q.z() + k.cx + 0.5));
    const auto v = static_cast<long>(std::floor(k.fy * q.y() / q.z() + k.cy + 0.5));
    const int r = static_cast<int>(std::ceil(k.fx * margin / q.z()));
    if (u - r < 0 || v - r < 0 || u + r >= k.width || v + r >= k.height) return std::nullopt;
    return Pixel{static_cast<int>(u), static_cast<int>(v), r, q.z()};
  }

  // The fraction of the fitted model's points (at pose, scale s) behind which the
  // sensor saw something farther away: free space where the model claims matter.
  // A disc or a box of a fruit's colour and footprint fits a fruit's view from the
  // front, but the fruit's top would stand where the camera sees the table.
  // A point counts only when every pixel within `free_space_margin` (metric, at its
  // depth) sees farther, so a pose or size a few millimetres off does not turn the
  // model's rim into violations; occluded points and pixels without a return say
  // nothing. The table is solid too: a model point sunk more than the tolerance into
  // it is contradicted (a fit could otherwise hide a fruit's top in the table).
  // The model as built: a filled underside is a guess, and a guess refuses no fit.
  // Needs the frame's image grid; 0 without one.
  double free_space_violation(const Frame& frame, const TableFrame& table, int model,
                              const Eigen::Isometry3d& pose, double s,
                              std::size_t samples = kFreeSpaceSamples) const {
    if (!has_image_grid(frame)) return 0.0;
    const Cloud& image = *frame.cloud;
    const Cloud& points = *views_.model(model).cloud;
    const Eigen::Isometry3d to_camera = frame.camera.T_robot_camera.inverse() * pose;
    const std::size_t step = std::max<std::size_t>(1, points.size() / samples);
    // The model points in the image first, then their neighbourhoods, each fetched a few
    // points ahead of the one tested (the frame is megabytes: its reads miss the cache).
    std::vector<Pixel> pixels;
    pixels.reserve(points.size() / step + 1);
    int seen = 0, violated = 0;
    for (std::size_t i = 0; i < points.size(); i += step) {
      const Eigen::Vector3d m = s * points[i].getVector3fMap().cast<double>();
      if (table.height(pose * m) < -free_space_tolerance_) {
        ++seen, ++violated;
        continue;
      }
      if (const auto pixel = pixel_of(frame, to_camera * m, free_space_margin_))
        pixels.push_back(*pixel);
    }
    constexpr std::size_t kAhead = 8;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      if (i + kAhead < pixels.size()) {
        const Pixel& next = pixels[i + kAhead];
        __builtin_prefetch(&image.at(next.u - next.r, next.v - next.r));
      }
      const auto [u, v, r, depth] = pixels[i];
      bool farther = true, any = false;
      for (int dv = -r; dv <= r && farther; ++dv)
        for (int du = -r; du <= r; ++du) {
          const float z = image.at(u + du, v + dv).z;
          if (!std::isfinite(z)) continue;
          any = true;
          if (z <= depth + free_space_tolerance_) {
            farther = false;
            break;
          }
        }
      if (!any) continue;
      ++seen;
      if (farther) ++violated;
    }
    return seen ? static_cast<double>(violated) / seen : 0.0;
  }

  // The share of the border of `indices` (each point's 4-neighbours outside them, with a
  // return; pixel indices of the frame's image grid) for which `counts(i, j)` holds, i
  // inside and j outside. 0 without the image grid.
  template <typename Counts>
  static double border_share(const Frame& frame, const pp::Indices& indices, Counts counts) {
    if (!has_image_grid(frame)) return 0.0;
    const Cloud& image = *frame.cloud;
    const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
    const std::unordered_set<int> in(indices.begin(), indices.end());
    int border = 0, counted = 0;
    for (int i : indices) {
      const int u = i % w, v = i / w;
      for (auto [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        if (u + du < 0 || u + du >= w || v + dv < 0 || v + dv >= h) continue;
        const int j = i + dv * w + du;
        if (in.count(j) || !std::isfinite(image[static_cast<std::size_t>(j)].z)) continue;
        ++border;
        counted += counts(i, j);
      }
    }
    return border ? static_cast<double>(counted) / border : 0.0;
  }

  // How much larger a share of a fit's points lies on one plane (within kFlatBand) than of
  // the model's own surface turned to the camera at that pose. A can's lid or a box's face
  // is flat where a fruit of its size and colour is round: fitted to one, a fruit model
  // explains its points as closely as a fruit's (1.5-2 mm RMS), but they lie on a plane.
  double flat_excess(const Cloud& cloud, const pp::Indices& points, const TableFrame& table,
                     const Placement& at) const {
    pp::PlaneOptions any_plane;
    any_plane.distance = kFlatBand;
    any_plane.max_tilt_deg = 0;
    any_plane.min_inlier_fraction = 0;
    const auto seen = pp::fit_plane(cloud, points, any_plane);
    const auto& model = views_.model(at.model);
    const Eigen::Vector3d centre = box_centre_at(at.model, at.pose, at.scale);
    pp::Positions turned;  // the model's half facing the camera
    for (const auto& q : *model.cloud) {
      const Eigen::Vector3d w = at.pose * (at.scale * q.getVector3fMap().cast<double>());
      if ((w - centre).dot(table.camera - centre) > 0) turned.push_back(w.cast<float>());
    }
    const auto own = pp::fit_plane(turned, any_plane);
    if (!seen || !own) return 0.0;
    return seen->inlier_fraction - own->inlier_fraction;
  }

  // The share of the border of a fit's points where the surface goes on above the table:
  // within kSeedStep in depth (more where the sensor's own depth steps are larger, as
  // the clustering gap grows: `cluster_range_tolerance` times the squared range) and
  // kSeedChromaStep in chromaticity. A fruit model fitted to a patch of a larger smooth
  // surface (a can's side, an apple's cap) ends where that surface does not; a fruit's
  // own outline is a step in depth or in colour. At 1.54 m a Kinect v1 steps 7.5 mm, so
  // with a fixed 6 mm a box's face seemed to end everywhere.
  double continued_share(const Frame& frame, const Cloud& cloud, const TableFrame& table,
                         const pp::Indices& indices) const {
    const Cloud& image = *frame.cloud;
    return border_share(frame, indices, [&](int i, int j) {
      const auto& pi = cloud[static_cast<std::size_t>(i)];
      const auto& pj = cloud[static_cast<std::size_t>(j)];
      const auto& seen = image[static_cast<std::size_t>(i)];
      const double range2 = seen.getVector3fMap().squaredNorm();  // camera frame
      const double step = std::max(kSeedStep, cluster_.range_tolerance * range2);
      return std::abs(image[static_cast<std::size_t>(j)].z - seen.z) <= step &&
             table.height(pj.getVector3fMap().cast<double>()) >= floor_height_ &&
             pp::chromaticity_distance(pi, pj) <= kSeedChromaStep;
    });
  }

  // The share of a cluster's border pixels whose surface lies nearer the camera than the
  // cluster's by the free-space tolerance: how much of its silhouette a neighbour in
  // front cuts.
  double occluded_share(const Frame& frame, const pp::Indices& indices) const {
    const Cloud& image = *frame.cloud;
    return border_share(frame, indices, [&](int i, int j) {
      return image[static_cast<std::size_t>(j)].z <
             image[static_cast<std::size_t>(i)].z - free_space_tolerance_;
    });
  }

  // The fitted model's surface turned to the camera (its points nearest the camera in
  // their pixel, where the frame has a return): the shares the frame sees where the
  // model puts it (within the free-space tolerance; with `own`, only on those cloud
  // indices) and past it (farther than that), 0 without the image grid.
  struct Surface {
    double covered = 0, overhang = 0;
  };
  Surface seen_surface(const Frame& frame, int model, ModelSurface surface,
                       const Eigen::Isometry3d& pose, double s,
                       const std::unordered_set<int>* own = nullptr) const {
    if (!has_image_grid(frame)) return {};
    const Cloud& image = *frame.cloud;
    const Eigen::Isometry3d to_camera = frame.camera.T_robot_camera.inverse() * pose;
    const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
    std::vector<Pixel> pixels;
    int u0 = w, u1 = -1, v0 = h, v1 = -1;
    for (const auto& p : views_.cloud(model, surface))
      if (const auto pixel =
              pixel_of(frame, to_camera * (s * p.getVector3fMap().cast<double>()), 0)) {
        pixels.push_back(*pixel);
        u0 = std::min(u0, pixel->u), u1 = std::max(u1, pixel->u);
        v0 = std::min(v0, pixel->v), v1 = std::max(v1, pixel->v);
      }
    // The depth of the model's nearest point in each pixel of its bounding box.
    const auto bw = static_cast<std::size_t>(u1 - u0 + 1);
    const auto cell = [&](int u, int v) {
      return static_cast<std::size_t>(v - v0) * bw + static_cast<std::size_t>(u - u0);
    };
    std::vector<double> nearest(pixels.empty() ? 0 : cell(u1, v1) + 1,
                                std::numeric_limits<double>::infinity());
    for (const Pixel& p : pixels) {
      double& d = nearest[cell(p.u, p.v)];
      d = std::min(d, p.depth);
    }
    // Seen past only where the 8 pixels around see past too: the silhouette's rim
    // pixels, which a pose a pixel off puts on either side, do not count.
    auto seen_past_around = [&](int u, int v, double depth) {
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          if (u + du < 0 || u + du >= w || v + dv < 0 || v + dv >= h) continue;
          const float z = image.at(u + du, v + dv).z;
          if (std::isfinite(z) && z <= depth + free_space_tolerance_) return false;
        }
      return true;
    };
    int facing = 0, seen = 0, past = 0;
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const double depth = nearest[cell(u, v)];
        if (!std::isfinite(depth)) continue;
        const float z = image.at(u, v).z;
        if (!std::isfinite(z)) continue;
        ++facing;
        if (std::abs(z - depth) <= free_space_tolerance_) {
          if (!own || own->count(v * w + u)) ++seen;
        } else if (z > depth && seen_past_around(u, v, depth))
          ++past;
      }
    if (!facing) return {};
    return {static_cast<double>(seen) / facing, static_cast<double>(past) / facing};
  }

  // An object on a table rests as it was modelled, its z up; a model reconstructed
  // without its underside lets the free fit roll an elongated fruit by ~10 deg, which
  // moves its centre by millimetres. When the fit of a model that is not symmetric
  // leans by less than `rest_max_tilt_deg`, the model is stood upright about its centre
  // and fitted again turning only about the table's normal; that fit replaces the free
  // one when it passes the same checks with an inlier RMS at most `rest_rms_tolerance`
  // above it. (Symmetric models keep the free fit: upright, round fruit sat lower.)
  void rest_on_table(const Cloud& cloud, const pp::Indices& indices, const Frame& frame,
                     const TableFrame& table, int model, ModelSurface surface, double s,
                     Fit& best) const {
    if (rest_max_tilt_deg_ <= 0 || views_.model(model).symmetric) return;
    const Eigen::Isometry3d& pose = best.pose;
    const Eigen::Vector3d up = table.up.normalized(), z = pose.linear().col(2);
    if (z.dot(up) < std::cos(rest_max_tilt_deg_ * kPi / 180)) return;
    const Eigen::Vector3d box_centre = s * views_.model(model).box_centre;
    const Eigen::Vector3d centre = pose * box_centre;
    Eigen::Isometry3d upright = Eigen::Isometry3d::Identity();
    upright.linear() = Eigen::Quaterniond::FromTwoVectors(z, up).toRotationMatrix() * pose.linear();
    upright.translation() = centre - upright.linear() * box_centre;
    const Fit rested =
        fit(cloud, indices, frame, table, model, surface, upright, s, Eigen::Vector3d::UnitZ());
    log().debug("resting fit: inliers {:.3f}, rms {:.4f} (free {:.4f}), violation {:.3f}",
                rested.inliers, rested.rms, best.rms, rested.violated);
    if (passes(rested) && rested.rms <= best.rms * (1 + rest_rms_tolerance_)) best = rested;
  }

  // ICP of the cluster (scaled back to model size) onto the model. The rotation is
  // free for every model: a "symmetric" fruit is never exactly symmetric (a carambola
  // on its side, a lemon's tips), and a wrong turn would pull its centre sideways.
  Eigen::Isometry3d refine_pose(const Cloud& cloud, const pp::Indices& indices, int model,
                                ModelSurface surface, const Eigen::Isometry3d& pose, double s,
                                std::size_t points, int iterations, IcpResult& r,
                                const Eigen::Vector3d& axis = Eigen::Vector3d::Zero()) const {
    const Eigen::Isometry3d inv = pose.inverse();
    Cloud source;
    const std::size_t step = std::max<std::size_t>(1, indices.size() / points);
    for (std::size_t i = 0; i < indices.size(); i += step) {
      auto p = cloud[indices[i]];
      p.getVector3fMap() = ((inv * p.getVector3fMap().cast<double>()) / s).cast<float>();
      source.push_back(p);
    }
    IcpOptions options = icp_;
    options.iterations = iterations;
    options.max_distance = icp_.max_distance / s;
    options.axis = axis;
    r = views_.aligner(model, surface).align(source, options);
    if (r.inlier_fraction < 0.5) return pose;
    // p_robot = pose * (s * q_init), q_model = D * q_init  =>  pose' = pose * S * D^-1 * S^-1.
    const Eigen::Isometry3d d = r.transform.inverse();
    Eigen::Isometry3d out = pose;
    out.linear() = pose.linear() * d.linear();
    out.translation() = pose.translation() + pose.linear() * (s * d.translation());
    return out;
  }

  pp::CroppedFrame robot_frame_;  // the frame in the robot frame, kept so its storage is reused
  std::unique_ptr<sortcell::localfeatures::Pipeline> fallback_;  // null: none
  pp::PlaneOptions plane_;
  pp::ClusterOptions cluster_;
  MeasureOptions measure_;
  IcpOptions icp_;
  std::string icp_mode_;
  CellGeometry cell_;
  ViewLibrary views_;
  bool crop_ = true;
  double plane_max_offset_ = 0.05, max_height_ = 0.3, min_height_ = 0.006;
  double min_height_noise_ = 0.0021;
  pp::MixedOutlineOptions mixed_outline_;
  double icp_min_inliers_ = 0.6, icp_max_rms_ = 0.0027, icp_max_rms_noise_ = 0.0017;
  double rms_bound_ = 0.0027;    // icp_max_rms_ grown by this frame's noise (set per frame)
  double floor_height_ = 0.006;  // min_height_ grown by this frame's noise (set per frame)
  double free_space_tolerance_ = 0.01, free_space_margin_ = 0.005;
  double max_free_space_violation_ = 0.15;
  double max_overhang_ = 0.08;
  double rest_max_tilt_deg_ = 30, rest_rms_tolerance_ = 0.5;
  std::size_t icp_points_ = 200;
  int screen_iterations_ = 4;
  double clean_violation_ = 0.01;
  int fine_yaws_ = 12;
  double max_distance_ = 1.25, min_scale_ = 0.8, max_scale_ = 1.2;
  int max_split_ = 1;
  pp::ClusterOptions colour_split_;  // chromaticity_tolerance 0: no colour split
  int threads_ = 2;
  // threads_ - 1 helpers once configured (none before: a plugin only listed starts none)
  std::unique_ptr<WorkerPool> pool_ = std::make_unique<WorkerPool>(0);
  int explain_rounds_ = 1;
  double fallback_max_rmse_ = 0.003;
  double fallback_min_colour_ = 0.6;
  double fallback_max_free_space_ = 0.1;
  double fallback_min_centre_height_ = 0.25;
  double fallback_rescale_ = 0.15;
  double fallback_second_rescale_ = 0.1;
  double fallback_drop_ = 0.005;
  double fallback_min_visible_ = 0.3;
  bool grow_from_ends_ = true;
  bool fallback_refit_ = true;
  // The surface of the fits of fruit that may lean or lie on others (refit, axis fit).
  ModelSurface leaning_ = ModelSurface::whole;
  bool axis_fit_ = true;
  double seed_spacing_ = 0.02;
  double seed_max_continued_ = 0.05, seed_max_continued_elongated_ = 0.25;
  double seed_max_flat_excess_ = 0.23;
  bool colour_correction_ = true;
  double colour_prior_ = 1.5;
  std::vector<Axis> model_axes_;  // each model cloud's principal axis (fit_along_axis)
  double min_flatness_ratio_ = 0.8;
  double flatness_window_ = 15 * kPi / 180;  // rad
  double explain_distance_ = 0.01;
};

}  // namespace sortcell::global

SORTCELL_PLUGIN(sortcell::global::GlobalRecogniser, sortcell::Recogniser, "global", "1.0.0",
                "segments the table, then names each cluster by global shape, colour and size");
