// Global shape descriptors of a cluster (PCL): VFH, CVFH or ESF, normalised so
// that the bins sum to 1. All PCL feature templates are instantiated in descriptors.cpp.
#pragma once

#include <string>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::global {

enum class Descriptor { None, Vfh, Cvfh, Esf };
Result<Descriptor> parse_descriptor(const std::string& name);

struct DescriptorOptions {
  Descriptor kind = Descriptor::Vfh;
  double voxel = 0.005;          // down-sampling before normals (m)
  double normal_radius = 0.015;  // normal estimation radius (m)
};

// The descriptor of the points, seen from `viewpoint` (same frame as the points).
// Empty for Descriptor::None or fewer than 10 points.
std::vector<float> describe(const Cloud& points, const Eigen::Vector3f& viewpoint,
                            const DescriptorOptions& options);

}  // namespace sortcell::global
