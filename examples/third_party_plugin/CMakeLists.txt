# A plugin built OUT of the sortcell tree, against the installed package only.
cmake_minimum_required(VERSION 3.25)
project(tallest_point LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(sortcell REQUIRED)   # sortcell::interfaces, sortcell::conformance, the two functions

sortcell_add_plugin(tallest_point SOURCES src/tallest_point.cpp)

enable_testing()
sortcell_add_contract_test(tallest_point_contract
  PLUGIN sortcell_plugin_tallest_point
  SOURCES tests/contract.cpp)
