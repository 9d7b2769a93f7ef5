sortcell_add_contract_test(global_contract PLUGIN sortcell_plugin_global
  SOURCES test_contract.cpp
  LIBRARIES sortcell::scene)
sortcell_target_defaults(global_contract)

add_executable(global_milk_test test_milk.cpp)
target_link_libraries(global_milk_test PRIVATE sortcell::conformance sortcell::scene)
add_dependencies(global_milk_test sortcell_plugin_global)
target_compile_definitions(global_milk_test PRIVATE
  SORTCELL_TEST_PLUGIN="$<TARGET_FILE:sortcell_plugin_global>"
  SORTCELL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
  SORTCELL_CONFIGS="${CMAKE_SOURCE_DIR}/configs")
sortcell_target_defaults(global_milk_test)
add_test(NAME global_milk_test COMMAND global_milk_test)
set_tests_properties(global_milk_test PROPERTIES LABELS "contract")

add_executable(global_nearest_grid_test test_nearest_grid.cpp ../src/nearest_grid.cpp)
target_link_libraries(global_nearest_grid_test PRIVATE sortcell::conformance sortcell::scene
                      sortcell::perception)
sortcell_target_defaults(global_nearest_grid_test)
add_test(NAME global_nearest_grid_test COMMAND global_nearest_grid_test)

add_executable(global_icp_test test_icp.cpp ../src/icp.cpp ../src/nearest_grid.cpp)
target_link_libraries(global_icp_test PRIVATE sortcell::conformance sortcell::scene
                      sortcell::perception pcl_features pcl_search pcl_kdtree)
sortcell_target_defaults(global_icp_test)
add_test(NAME global_icp_test COMMAND global_icp_test)

add_executable(global_fruit_test test_fruit.cpp)
target_link_libraries(global_fruit_test PRIVATE sortcell::conformance sortcell::render)
add_dependencies(global_fruit_test sortcell_plugin_global)
target_compile_definitions(global_fruit_test PRIVATE
  SORTCELL_TEST_PLUGIN="$<TARGET_FILE:sortcell_plugin_global>"
  SORTCELL_CONFIGS="${CMAKE_SOURCE_DIR}/configs")
sortcell_target_defaults(global_fruit_test)
add_test(NAME global_fruit_test COMMAND global_fruit_test)
set_tests_properties(global_fruit_test PROPERTIES LABELS "contract")
