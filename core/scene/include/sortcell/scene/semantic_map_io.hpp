// The semantic map XML (DESIGN.md "Semantic map"):
//
//   <semantic_map frame="robot" stamp="12.5">
//     <object id="1" category="fruit" name="apple" colour="red" shape="sphere" size="big"
//             x="0.412" y="-0.105" z="0.037" qx="0" qy="0" qz="0.38" qw="0.92"
//             length="0.081" width="0.079" height="0.074" confidence="0.93" model="013_apple"/>
//     <object id="7" category="container" name="basket" location="left" x=... />
//   </semantic_map>
//
// Attributes may come in any order; unknown ones are kept in SceneObject::extra
// and written back. id, category, name, x, y, z are required; the quaternion
// defaults to identity, extents and confidence to 0.
#pragma once

#include <filesystem>
#include <string>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::scene {

Result<SemanticMap> read_semantic_map(const std::filesystem::path& path);
// Errors read `FILE_NAME:LINE:COL: error: reason`.
Result<SemanticMap> parse_semantic_map(const std::string& xml, const std::string& file_name);

std::string format_semantic_map(const SemanticMap& map);
// Atomic: a temporary file beside `path`, then rename.
Status write_semantic_map(const std::filesystem::path& path, const SemanticMap& map);

}  // namespace sortcell::scene
