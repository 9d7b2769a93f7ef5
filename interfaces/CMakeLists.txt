# sortcell::interfaces: the six plugin interfaces, their data types, parameter
# declarations, the clock, and PluginLibrary (open + check one plugin file).
add_library(sortcell_interfaces SHARED
  src/clock.cpp
  src/params.cpp
  src/plugin.cpp
  src/plugin_library.cpp)
add_library(sortcell::interfaces ALIAS sortcell_interfaces)
set_target_properties(sortcell_interfaces PROPERTIES
  OUTPUT_NAME sortcell_interfaces
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME interfaces)
target_include_directories(sortcell_interfaces PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sortcell_interfaces PUBLIC cxx_std_20)
# PCL's point types only need its headers; linking pcl_common keeps them consistent.
target_include_directories(sortcell_interfaces SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(sortcell_interfaces
  PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog pcl_common
  PRIVATE Boost::filesystem ${CMAKE_DL_LIBS})
sortcell_target_defaults(sortcell_interfaces)

# sortcell::conformance: header-only doctest contract suites per interface.
add_library(sortcell_conformance INTERFACE)
add_library(sortcell::conformance ALIAS sortcell_conformance)
set_target_properties(sortcell_conformance PROPERTIES EXPORT_NAME conformance)
target_include_directories(sortcell_conformance INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/conformance/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_conformance INTERFACE sortcell_interfaces doctest::doctest)
