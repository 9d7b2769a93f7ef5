sortcell_add_contract_test(cshot_contract PLUGIN sortcell_plugin_cshot
  SOURCES test_contract.cpp
  LIBRARIES sortcell::scene)
target_include_directories(cshot_contract PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../core/localfeatures/tests)
sortcell_target_defaults(cshot_contract)
