# SceneSource `synthetic`: Kinect v1-like frames of the simulated world (core/render).
sortcell_add_plugin(synthetic SOURCES synthetic_source.cpp LIBRARIES sortcell::render sortcell::scene)

if(SORTCELL_BUILD_TESTS)
  sortcell_add_contract_test(synthetic.contract PLUGIN sortcell_plugin_synthetic
    SOURCES tests/main.cpp tests/test_synthetic_source.cpp
    LIBRARIES sortcell::render sortcell::scene)
  sortcell_target_defaults(synthetic.contract)
endif()
