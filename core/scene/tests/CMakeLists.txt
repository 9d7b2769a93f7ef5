add_executable(test_scene
  test_main.cpp
  test_camera_io.cpp
  test_semantic_map_io.cpp
  test_cloud_io.cpp
  test_world.cpp
  test_model_library.cpp
  test_model_builder.cpp)
target_link_libraries(test_scene PRIVATE sortcell_scene pcl_io doctest::doctest)
target_compile_definitions(test_scene PRIVATE
  SORTCELL_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
sortcell_target_defaults(test_scene)
add_test(NAME scene.unit COMMAND test_scene "--test-case-exclude=model build*")
set_tests_properties(scene.unit PROPERTIES LABELS unit)
# Renders views and builds models: seconds, not milliseconds.
add_test(NAME scene.model_build COMMAND test_scene "--test-case=model build*")
set_tests_properties(scene.model_build PROPERTIES LABELS "unit;slow")
