# The fuzz entry points and what each needs, shared by the libFuzzer targets
# (CMakeLists.txt here) and the regression test (regressions/CMakeLists.txt).
set(SORTCELL_FUZZ_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(SORTCELL_FUZZ_TARGETS
  program understanding_en understanding_zh semantic_map cell_config rule_base pcd can camera)

find_package(nlohmann_json 3 REQUIRED)

# sortcell_fuzz_entry_deps(<target> <entry>): includes, definitions and libraries
# of one entry point; <entry> "all" gives every one.
function(sortcell_fuzz_entry_deps target entry)
  target_include_directories(${target} PRIVATE "${SORTCELL_FUZZ_DIR}")
  target_compile_definitions(${target} PRIVATE SORTCELL_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(entry STREQUAL "program" OR entry STREQUAL "all")
    target_link_libraries(${target} PRIVATE robot_language_core sortcell::kinematics sortcell_program)
  endif()
  if(entry MATCHES "^understanding" OR entry STREQUAL "all")
    target_link_libraries(${target} PRIVATE sortcell::understanding nlohmann_json::nlohmann_json)
  endif()
  if(entry MATCHES "^(semantic_map|pcd|camera|all)$")
    target_link_libraries(${target} PRIVATE sortcell::scene)
  endif()
  if(entry STREQUAL "cell_config" OR entry STREQUAL "all")
    target_link_libraries(${target} PRIVATE sortcell_kernel)
  endif()
  if(entry STREQUAL "rule_base" OR entry STREQUAL "all")
    # The rule store is private to the topic-tree plugin: compiled in, as its own tests do.
    target_sources(${target} PRIVATE "${PROJECT_SOURCE_DIR}/plugins/topic-tree/src/rule_store.cpp")
    target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/plugins/topic-tree/src")
    target_link_libraries(${target} PRIVATE sortcell::interfaces yaml-cpp)
  endif()
  if(entry STREQUAL "can" OR entry STREQUAL "all")
    target_link_libraries(${target} PRIVATE sortcell::canopen)
  endif()
endfunction()
