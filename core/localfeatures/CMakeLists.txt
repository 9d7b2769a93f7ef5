# sortcell::localfeatures: the local-feature recognition pipeline (keypoints,
# descriptors, matching, RANSAC, ICP, verification) of the cshot and fpfh plugins.
# The PCL-heavy templates live in src/features.cpp only.
find_package(FLANN QUIET)
add_library(sortcell_localfeatures SHARED
  src/features.cpp
  src/model_cache.cpp
  src/pipeline.cpp
  src/recogniser.cpp)
add_library(sortcell::localfeatures ALIAS sortcell_localfeatures)
set_target_properties(sortcell_localfeatures PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME localfeatures)
target_include_directories(sortcell_localfeatures PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_localfeatures
  PUBLIC sortcell::interfaces sortcell::scene
  PRIVATE sortcell::perception pcl_features pcl_keypoints pcl_kdtree pcl_search lz4)
sortcell_target_defaults(sortcell_localfeatures)
install(TARGETS sortcell_localfeatures LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/sortcell DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
