# Recogniser `global`: segmentation first, then one global description per cluster.
sortcell_add_plugin(global
  SOURCES
    src/global_recogniser.cpp
    src/view_library.cpp
    src/features.cpp
    src/descriptors.cpp
    src/icp.cpp
    src/nearest_grid.cpp
  LIBRARIES sortcell::perception sortcell::scene sortcell::localfeatures pcl_features pcl_filters pcl_kdtree pcl_search lz4
            Boost::headers Threads::Threads)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Writes configs/models/milk from the shared PCL data (run by hand, output committed).
add_executable(global_make_milk_models tools/make_milk_models.cpp)
target_link_libraries(global_make_milk_models PRIVATE sortcell::perception sortcell::scene)
sortcell_target_defaults(global_make_milk_models)
