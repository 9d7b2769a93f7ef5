# JointBus `socketcan`: CANopen CiA 402 drives over SocketCAN (or simulated drives).
sortcell_add_plugin(socketcan SOURCES socketcan.cpp LIBRARIES sortcell::canopen Threads::Threads)

if(SORTCELL_BUILD_TESTS)
  sortcell_add_contract_test(socketcan.contract PLUGIN sortcell_plugin_socketcan
    SOURCES tests/main.cpp tests/test_contract.cpp tests/test_socketcan.cpp
    LIBRARIES sortcell::canopen)
  sortcell_target_defaults(socketcan.contract)
endif()
