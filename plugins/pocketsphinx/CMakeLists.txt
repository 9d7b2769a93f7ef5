# SpeechIO `pocketsphinx`: PocketSphinx recognition with a generated grammar,
# espeak-ng speech out, PulseAudio for the sound devices.
find_package(PkgConfig REQUIRED)
# Debian's sphinxbase.pc names /usr/include/sphinxbase, which does not exist:
# keep only the include folders that do.
pkg_check_modules(SPHINX REQUIRED pocketsphinx sphinxbase)
set(SPHINX_INCLUDES "")
foreach(dir IN LISTS SPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND SPHINX_INCLUDES "${dir}")
  endif()
endforeach()
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(PULSE_SIMPLE REQUIRED IMPORTED_TARGET libpulse-simple)
find_package(Threads REQUIRED)

# The plugin's parts as a static library, so its tests reach them too.
add_library(sortcell_speech_parts STATIC
  src/accent.cpp
  src/audio.cpp
  src/capture.cpp
  src/decoder.cpp
  src/grammar.cpp
  src/voice.cpp)
target_include_directories(sortcell_speech_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(sortcell_speech_parts SYSTEM PRIVATE ${SPHINX_INCLUDES})
target_link_libraries(sortcell_speech_parts
  PUBLIC sortcell::interfaces sortcell::understanding
  PRIVATE ${SPHINX_LINK_LIBRARIES} PkgConfig::ESPEAK_NG PkgConfig::PULSE_SIMPLE Threads::Threads)
set_target_properties(sortcell_speech_parts PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
sortcell_target_defaults(sortcell_speech_parts)

sortcell_add_plugin(pocketsphinx
  SOURCES src/pocketsphinx_plugin.cpp
  LIBRARIES sortcell_speech_parts sortcell::understanding spdlog::spdlog)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
