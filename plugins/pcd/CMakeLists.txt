# SceneSource `pcd`: frames from PCD/PLY files (a file, a folder, a numbered sequence).
sortcell_add_plugin(pcd SOURCES pcd_source.cpp LIBRARIES sortcell::scene)

if(SORTCELL_BUILD_TESTS)
  sortcell_add_contract_test(pcd.contract PLUGIN sortcell_plugin_pcd
    SOURCES tests/main.cpp tests/test_pcd_source.cpp
    LIBRARIES sortcell::scene)
  target_compile_definitions(pcd.contract PRIVATE
    SORTCELL_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  sortcell_target_defaults(pcd.contract)
endif()
