cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK (pulled in by PCL's config) needs MPI::MPI_C.
project(sortcell VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(SORTCELL_SANITIZE OFF CACHE STRING "OFF, address (ASan + UBSan) or thread (TSan)")
option(SORTCELL_BUILD_TESTS "Build the tests" ON)
option(SORTCELL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; see tools/fuzz.sh)" OFF)
set(SORTCELL_SKIP_PLUGINS "" CACHE STRING "Plugin folders under plugins/ not to build (;-list)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SortcellBuild)      # warnings, sanitizers, ccache, output folders
include(SortcellDependencies)
include(SortcellPlugin)     # sortcell_add_plugin(), sortcell_add_contract_test()

if(SORTCELL_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(interfaces)

# Public support libraries and the kernel. Each folder is one library.
foreach(part IN ITEMS scene render calibration understanding kinematics canopen perception localfeatures program kernel cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/core/${part}/CMakeLists.txt")
    add_subdirectory(core/${part})
  endif()
endforeach()

file(GLOB plugin_lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/plugins/*/CMakeLists.txt")
list(SORT plugin_lists)
foreach(list_file IN LISTS plugin_lists)
  get_filename_component(dir "${list_file}" DIRECTORY)
  get_filename_component(plugin "${dir}" NAME)
  if(NOT plugin IN_LIST SORTCELL_SKIP_PLUGINS)
    add_subdirectory("${dir}")
  endif()
endforeach()

add_subdirectory(tools)
add_subdirectory(bench)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SORTCELL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(SortcellInstall)
