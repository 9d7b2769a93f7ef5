sortcell_add_contract_test(global_contract PLUGIN sortcell_plugin_global
  SOURCES test_contract.cpp
  LIBRARIES sortcell::scene)
sortcell_target_defaults(global_contract)

sortcell_add_contract_test(global_milk_test PLUGIN sortcell_plugin_global
  SOURCES test_milk.cpp
  LIBRARIES sortcell::scene)
target_compile_definitions(global_milk_test PRIVATE
  SORTCELL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
  SORTCELL_CONFIGS="${CMAKE_SOURCE_DIR}/configs")
sortcell_target_defaults(global_milk_test)

add_executable(global_nearest_grid_test test_nearest_grid.cpp ../src/nearest_grid.cpp)
target_link_libraries(global_nearest_grid_test PRIVATE sortcell::conformance sortcell::scene
                      sortcell::perception)
sortcell_target_defaults(global_nearest_grid_test)
add_test(NAME global_nearest_grid_test COMMAND global_nearest_grid_test)

add_executable(global_worker_pool_test test_worker_pool.cpp)
target_link_libraries(global_worker_pool_test PRIVATE doctest::doctest Boost::headers Threads::Threads)
sortcell_target_defaults(global_worker_pool_test)
add_test(NAME global_worker_pool_test COMMAND global_worker_pool_test)
set_tests_properties(global_worker_pool_test PROPERTIES TIMEOUT 60)

add_executable(global_icp_test test_icp.cpp ../src/icp.cpp ../src/nearest_grid.cpp)
target_link_libraries(global_icp_test PRIVATE sortcell::conformance sortcell::scene
                      sortcell::perception pcl_features pcl_search pcl_kdtree)
sortcell_target_defaults(global_icp_test)
add_test(NAME global_icp_test COMMAND global_icp_test)

sortcell_add_contract_test(global_fruit_test PLUGIN sortcell_plugin_global
  SOURCES test_fruit.cpp
  LIBRARIES sortcell::render sortcell::perception)
target_compile_definitions(global_fruit_test PRIVATE
  SORTCELL_CONFIGS="${CMAKE_SOURCE_DIR}/configs"
  SORTCELL_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
sortcell_target_defaults(global_fruit_test)

# Scenes of bench/other_renderer.py (numpy, PIL and scipy under the system's python3).
find_program(SORTCELL_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SORTCELL_PYTHON3 NAMES python3)
sortcell_add_contract_test(global_other_renderer_test PLUGIN sortcell_plugin_global
  SOURCES test_other_renderer.cpp
  LIBRARIES sortcell::scene sortcell::perception)
target_compile_definitions(global_other_renderer_test PRIVATE
  SORTCELL_CONFIGS="${CMAKE_SOURCE_DIR}/configs"
  SORTCELL_PYTHON3="${SORTCELL_PYTHON3}"
  SORTCELL_OTHER_RENDERER="${CMAKE_SOURCE_DIR}/bench/other_renderer.py")
sortcell_target_defaults(global_other_renderer_test)
