# SceneSource `pcd`: frames from PCD/PLY files (a file, a folder, a numbered sequence).
sortcell_add_plugin(pcd SOURCES pcd_source.cpp LIBRARIES sortcell::scene)

if(SORTCELL_BUILD_TESTS)
  sortcell_add_contract_test(pcd.contract PLUGIN sortcell_plugin_pcd
    SOURCES tests/main.cpp tests/test_pcd_source.cpp
    LIBRARIES sortcell::scene)
  # The independent renderer of the "rendered by an independent ray caster" case: the
  # system's python3 first (Debian's python3-numpy lives there).
  find_program(SORTCELL_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(SORTCELL_PYTHON3 NAMES python3)
  target_compile_definitions(pcd.contract PRIVATE
    SORTCELL_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    SORTCELL_PYTHON3="${SORTCELL_PYTHON3}"
    SORTCELL_RAYCAST_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/tests/raycast_scene.py"
    SORTCELL_RAYCAST_MESH="${PROJECT_SOURCE_DIR}/configs/assets/ycb/013_apple/mesh.ply")
  sortcell_target_defaults(pcd.contract)
endif()
