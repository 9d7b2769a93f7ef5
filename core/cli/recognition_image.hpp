// `sortcell recognise --image`: what was recognised, drawn on the camera image.
#pragma once

#include "sortcell/render/mesh.hpp"
#include "sortcell/types.hpp"

namespace sortcell::cli {

// Draws every object of `map` that is not a container into `image` (the camera's
// view, `camera`'s intrinsics): its box as projected edges (green for named objects,
// red for unknown ones), its pose as axes (x red, y green, z blue) and a label with
// its name and colour. Parts outside the image or behind the camera are skipped.
void draw_recognition(render::Image& image, const Camera& camera, const SemanticMap& map);

}  // namespace sortcell::cli
