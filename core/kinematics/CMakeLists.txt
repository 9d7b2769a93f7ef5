# sortcell::kinematics: the arm (URDF via urdfdom, solved with orocos-kdl).
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)

add_library(sortcell_kinematics SHARED src/arm.cpp)
add_library(sortcell::kinematics ALIAS sortcell_kinematics)
set_target_properties(sortcell_kinematics PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME kinematics)
target_include_directories(sortcell_kinematics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(sortcell_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS}
  ${urdfdom_INCLUDE_DIRS})
target_link_libraries(sortcell_kinematics
  PUBLIC sortcell::interfaces
  PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model console_bridge)
sortcell_target_defaults(sortcell_kinematics)
install(TARGETS sortcell_kinematics
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_executable(test_kinematics tests/test_arm.cpp)
  target_link_libraries(test_kinematics PRIVATE sortcell_kinematics doctest::doctest)
  target_compile_definitions(test_kinematics PRIVATE
    SORTCELL_ARM_URDF="${PROJECT_SOURCE_DIR}/configs/arm/sortcell_arm.urdf")
  sortcell_target_defaults(test_kinematics)
  add_test(NAME kinematics.arm COMMAND test_kinematics)
  set_tests_properties(kinematics.arm PROPERTIES LABELS unit)
endif()
