# LanguageBackend `robot-language`. The language itself (lexer, parser,
# compiler, emitter) is a static library so its tests reach inside it.
add_library(robot_language_core STATIC
  src/lexer.cpp src/parser.cpp src/compiler.cpp src/emitter.cpp)
target_include_directories(robot_language_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(robot_language_core PUBLIC sortcell::interfaces sortcell::kinematics)
set_target_properties(robot_language_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
sortcell_target_defaults(robot_language_core)

sortcell_add_plugin(robot-language SOURCES src/plugin.cpp LIBRARIES robot_language_core)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
