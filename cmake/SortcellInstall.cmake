# Installs the public parts and exports the CMake package find_package(sortcell):
# sortcell::interfaces, sortcell::conformance, sortcell_add_plugin(), sortcell_add_contract_test().
include(CMakePackageConfigHelpers)

install(TARGETS sortcell_interfaces sortcell_conformance EXPORT sortcellTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY interfaces/include/sortcell interfaces/conformance/include/sortcell
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sortcellTargets NAMESPACE sortcell:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sortcell)

configure_package_config_file(cmake/sortcellConfig.cmake.in
  "${CMAKE_BINARY_DIR}/sortcellConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sortcell)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/sortcellConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_BINARY_DIR}/sortcellConfig.cmake"
              "${CMAKE_BINARY_DIR}/sortcellConfigVersion.cmake"
              cmake/SortcellPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sortcell)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sortcell/configs)
