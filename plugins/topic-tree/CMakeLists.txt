# RuleMatcher `topic-tree`: rule base (topic tree), map_match, guidance, persistence.
sortcell_add_plugin(topic-tree
  SOURCES src/plugin.cpp src/topic_tree.cpp src/rule_store.cpp
  LIBRARIES sortcell::understanding yaml-cpp)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
