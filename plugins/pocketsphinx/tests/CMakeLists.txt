# PocketSphinx's own test audio (goforward) from the shared data, when present.
set(SPEECH_TEST_DATA "${PROJECT_SOURCE_DIR}/../shared/data/speech/pocketsphinx")

add_executable(test_speech_parts test_speech_parts.cpp)
target_link_libraries(test_speech_parts PRIVATE sortcell_speech_parts doctest::doctest)
target_compile_definitions(test_speech_parts PRIVATE
  SPEECH_TEST_DATA="${SPEECH_TEST_DATA}"
  SORTCELL_LEXICON_DIR="${PROJECT_SOURCE_DIR}/configs/lexicon")
sortcell_target_defaults(test_speech_parts)
add_test(NAME speech_parts COMMAND test_speech_parts)
set_tests_properties(speech_parts PROPERTIES LABELS "unit")

# The spoken-command cases run in a process of their own: libespeak-ng's audio
# for the same text changes after the plugin's earlier say() calls (Mandarin
# voice, other rate), and these cases need the plain en-us voice.
set(POCKETSPHINX_SPOKEN "*spoken command is heard*,*off-domain speech*,*not on the table are still heard*")
sortcell_add_contract_test(test_pocketsphinx_contract PLUGIN sortcell_plugin_pocketsphinx
  SOURCES test_pocketsphinx.cpp
  ARGS "--test-case-exclude=${POCKETSPHINX_SPOKEN}"
  LIBRARIES sortcell_speech_parts sortcell::understanding doctest::doctest)
target_compile_definitions(test_pocketsphinx_contract PRIVATE
  SORTCELL_EXTRA_DIC="${PROJECT_SOURCE_DIR}/configs/speech/extra.dic")
sortcell_target_defaults(test_pocketsphinx_contract)
set_tests_properties(test_pocketsphinx_contract PROPERTIES LABELS "contract;slow")
add_test(NAME pocketsphinx_spoken COMMAND test_pocketsphinx_contract "--test-case=${POCKETSPHINX_SPOKEN}")
set_tests_properties(pocketsphinx_spoken PROPERTIES LABELS "slow")

# The session of `sortcell run` with spoken turns (`wav:` lines), on the simulator.
add_executable(test_wav_session test_wav_session.cpp)
target_link_libraries(test_wav_session PRIVATE sortcell_speech_parts sortcell_kernel
  sortcell::conformance doctest::doctest)
target_compile_definitions(test_wav_session PRIVATE SORTCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sortcell_target_defaults(test_wav_session)
add_test(NAME session.wav COMMAND test_wav_session)
set_tests_properties(session.wav PROPERTIES LABELS "session")
