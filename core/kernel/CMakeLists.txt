# sortcell_kernel: the loader, the cell config, the Cell (services + plugin
# instances) and the session. Private: plugins never link it.
add_library(sortcell_kernel STATIC
  src/cell.cpp
  src/config.cpp
  src/faults.cpp
  src/loader.cpp)
target_include_directories(sortcell_kernel PUBLIC include)
target_link_libraries(sortcell_kernel PUBLIC sortcell::interfaces spdlog::spdlog yaml-cpp)
target_compile_definitions(sortcell_kernel PRIVATE
  SORTCELL_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
# Services come from the public support libraries as they exist.
foreach(lib IN ITEMS scene kinematics)
  if(TARGET sortcell_${lib})
    string(TOUPPER ${lib} upper)
    target_link_libraries(sortcell_kernel PUBLIC sortcell_${lib})
    target_compile_definitions(sortcell_kernel PUBLIC SORTCELL_HAVE_${upper})
  endif()
endforeach()
sortcell_target_defaults(sortcell_kernel)
