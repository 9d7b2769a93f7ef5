# bench/: measurements side by side (bench/run.sh drives them and writes docs/benchmarks.md).
add_executable(sortcell-bench-recognition bench_recognition.cpp)
target_link_libraries(sortcell-bench-recognition PRIVATE sortcell_kernel sortcell_perception
                      sortcell_scene pcl_io pcl_common CLI11::CLI11 nlohmann_json::nlohmann_json)
sortcell_target_defaults(sortcell-bench-recognition)

# The PCL tutorial's correspondence grouping (uniform sampling + SHOT352 + geometric
# consistency) as a peer: it links PCL, the scene library, and perception for the same
# work-area crop sortcell's recognisers make.
add_executable(sortcell-bench-pcl-baseline pcl_baseline.cpp)
target_link_libraries(sortcell-bench-pcl-baseline PRIVATE sortcell_scene sortcell_perception CLI11::CLI11
                      nlohmann_json::nlohmann_json ${PCL_LIBRARIES})
target_include_directories(sortcell-bench-pcl-baseline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
sortcell_target_defaults(sortcell-bench-pcl-baseline)

if(SORTCELL_BUILD_TESTS)
  # The drawing behind `sortcell recognise --image` (core/cli/recognition_image.cpp).
  add_executable(test_recognition_image tests/test_recognition_image.cpp
                 ${PROJECT_SOURCE_DIR}/core/cli/recognition_image.cpp)
  target_include_directories(test_recognition_image PRIVATE ${PROJECT_SOURCE_DIR}/core/cli)
  target_link_libraries(test_recognition_image PRIVATE sortcell_render doctest::doctest)
  sortcell_target_defaults(test_recognition_image)
  add_test(NAME bench.recognition_image COMMAND test_recognition_image)
  set_tests_properties(bench.recognition_image PROPERTIES LABELS unit)

  add_test(NAME bench.tools COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/bench_tools_test.sh
           $<TARGET_FILE:sortcell-bench-recognition> ${PROJECT_SOURCE_DIR}/../shared/data
           ${PROJECT_SOURCE_DIR}/configs/milk_scene.yaml)
  set_tests_properties(bench.tools PROPERTIES LABELS unit)
endif()
