# sortcell::scene: what the cell sees and keeps — camera.yaml, cloud files, the
# semantic map XML, object models and the simulated world.
add_library(sortcell_scene SHARED
  src/atomic_file.cpp
  src/camera_io.cpp
  src/cloud_io.cpp
  src/model_builder.cpp
  src/model_library.cpp
  src/semantic_map_io.cpp
  src/world.cpp)
add_library(sortcell::scene ALIAS sortcell_scene)
set_target_properties(sortcell_scene PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME scene)
target_include_directories(sortcell_scene PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_scene
  PUBLIC sortcell::interfaces yaml-cpp
  PRIVATE pcl_io pcl_common pcl_filters pcl_features pcl_search pcl_kdtree pcl_segmentation
          pcl_sample_consensus pcl_registration pcl_surface pugixml::pugixml spdlog::spdlog)
sortcell_target_defaults(sortcell_scene)
# GCC 12 reports -Warray-bounds inside Eigen 3.4's umeyama (SSE loads), instantiated by
# PCL's ICP: a known false positive of that pair, not in this project's code.
set_source_files_properties(src/model_builder.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
install(TARGETS sortcell_scene LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
