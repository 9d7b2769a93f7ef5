# JointBus `simulator`: kinematic joint simulation, grasping in the simulated world, faults.
sortcell_add_plugin(simulator SOURCES simulator.cpp LIBRARIES sortcell::canopen)

if(SORTCELL_BUILD_TESTS)
  sortcell_add_contract_test(simulator.contract PLUGIN sortcell_plugin_simulator
    SOURCES tests/main.cpp tests/test_contract.cpp tests/test_simulator.cpp
    LIBRARIES sortcell::canopen)
  sortcell_target_defaults(simulator.contract)
  # With the real arm model and simulated world: grasping and dropping objects.
  if(TARGET sortcell_scene AND TARGET sortcell_kinematics)
    sortcell_add_contract_test(simulator.world PLUGIN sortcell_plugin_simulator
      SOURCES tests/main.cpp tests/test_world.cpp
      LIBRARIES sortcell::canopen sortcell::scene sortcell::kinematics)
    target_compile_definitions(simulator.world PRIVATE
      SORTCELL_ARM_URDF="${CMAKE_CURRENT_SOURCE_DIR}/../../configs/arm/sortcell_arm.urdf")
    sortcell_target_defaults(simulator.world)
    set_tests_properties(simulator.world PROPERTIES LABELS "unit")
  endif()
endif()
