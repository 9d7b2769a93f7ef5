# sortcell_kernel: the loader, the cell config, the Cell (services + plugin
# instances) and the session. Private: plugins never link it.
add_library(sortcell_kernel STATIC
  src/cell.cpp
  src/config.cpp
  src/containers.cpp
  src/faults.cpp
  src/loader.cpp
  src/session.cpp)
target_include_directories(sortcell_kernel PUBLIC include)
target_link_libraries(sortcell_kernel PUBLIC sortcell::interfaces spdlog::spdlog yaml-cpp)
target_compile_definitions(sortcell_kernel PRIVATE
  SORTCELL_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
# The kernel's services and the session's steps come from the public support libraries.
target_link_libraries(sortcell_kernel PUBLIC
  sortcell_scene sortcell_render sortcell_kinematics sortcell_understanding sortcell_program)
target_link_libraries(sortcell_kernel PRIVATE nlohmann_json::nlohmann_json)
sortcell_target_defaults(sortcell_kernel)
