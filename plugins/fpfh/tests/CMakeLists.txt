sortcell_add_contract_test(fpfh_contract PLUGIN sortcell_plugin_fpfh
  SOURCES test_contract.cpp
  LIBRARIES sortcell::scene)
target_include_directories(fpfh_contract PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../core/localfeatures/tests)
sortcell_target_defaults(fpfh_contract)
