# sortcell::render: meshes, procedural objects, a software rasteriser with a Kinect v1
# noise model, and the scene generator behind `sortcell synth` and the synthetic source.
find_package(PNG REQUIRED)

add_library(sortcell_render SHARED
  src/mesh.cpp)
add_library(sortcell::render ALIAS sortcell_render)
target_include_directories(sortcell_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(sortcell_render PUBLIC sortcell::interfaces PRIVATE PNG::PNG)
sortcell_target_defaults(sortcell_render)

# Offline tool of scripts/make_assets.sh (VTK's quadric decimation through PCL).
add_executable(sortcell_make_assets tools/make_assets.cpp)
target_link_libraries(sortcell_make_assets PRIVATE sortcell_render ${PCL_LIBRARIES})
sortcell_target_defaults(sortcell_make_assets)
