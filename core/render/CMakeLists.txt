# sortcell::render: meshes, procedural objects, a software rasteriser with a Kinect v1
# noise model, and the scene generator behind `sortcell synth` and the synthetic source.
find_package(PNG REQUIRED)

add_library(sortcell_render SHARED
  src/catalogue.cpp
  src/mesh.cpp
  src/procedural.cpp
  src/rasteriser.cpp
  src/scene.cpp)
add_library(sortcell::render ALIAS sortcell_render)
target_include_directories(sortcell_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(sortcell_render PUBLIC sortcell::interfaces sortcell::scene PRIVATE PNG::PNG)
target_compile_definitions(sortcell_render PRIVATE
  SORTCELL_RENDER_SOURCE_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/../../configs/assets"
  SORTCELL_RENDER_INSTALL_ASSETS="${CMAKE_INSTALL_FULL_DATADIR}/sortcell/configs/assets")
set_target_properties(sortcell_render PROPERTIES OUTPUT_NAME sortcell_render)
sortcell_target_defaults(sortcell_render)
install(TARGETS sortcell_render LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Offline tool of scripts/make_assets.sh (VTK's quadric decimation through PCL).
add_executable(sortcell_make_assets tools/make_assets.cpp)
target_link_libraries(sortcell_make_assets PRIVATE sortcell_render ${PCL_LIBRARIES})
sortcell_target_defaults(sortcell_make_assets)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
