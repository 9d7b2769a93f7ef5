# sortcell::understanding: lexicons, lexical/syntax/semantic analysis of
# commands (en, zh), the guidance base, and the `sortcell parse` JSON.
find_package(nlohmann_json 3 REQUIRED)

add_library(sortcell_understanding SHARED
  src/text.cpp
  src/lexicon.cpp
  src/lexical.cpp
  src/understanding.cpp
  src/json.cpp
  src/guidance.cpp)
add_library(sortcell::understanding ALIAS sortcell_understanding)
set_target_properties(sortcell_understanding PROPERTIES
  OUTPUT_NAME sortcell_understanding
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME understanding)
target_include_directories(sortcell_understanding PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_understanding
  PUBLIC sortcell::interfaces
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(sortcell_understanding PRIVATE
  SORTCELL_SOURCE_LEXICON_DIR="${PROJECT_SOURCE_DIR}/configs/lexicon"
  SORTCELL_INSTALL_LEXICON_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sortcell/configs/lexicon")
sortcell_target_defaults(sortcell_understanding)

# The lexicons are installed with the rest of configs/ (share/sortcell/configs/lexicon).
install(TARGETS sortcell_understanding LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
