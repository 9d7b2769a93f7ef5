# The generic and the RuleMatcher contract against the real plugin file, plus
# the paper's dialogue (en, zh) and the rule base file.
sortcell_add_contract_test(topic_tree_contract
  PLUGIN sortcell_plugin_topic-tree
  SOURCES test_contract.cpp)
target_compile_definitions(topic_tree_contract PRIVATE
  SORTCELL_TEST_LEXICON_DIR="${PROJECT_SOURCE_DIR}/configs/lexicon")
sortcell_target_defaults(topic_tree_contract)

sortcell_add_contract_test(topic_tree_tests
  PLUGIN sortcell_plugin_topic-tree
  SOURCES test_dialogue.cpp test_rule_base.cpp ../src/topic_tree.cpp ../src/rule_store.cpp
  LIBRARIES sortcell::understanding yaml-cpp)
target_include_directories(topic_tree_tests PRIVATE ../src)
target_compile_definitions(topic_tree_tests PRIVATE
  SORTCELL_TEST_LEXICON_DIR="${PROJECT_SOURCE_DIR}/configs/lexicon")
sortcell_target_defaults(topic_tree_tests)
set_tests_properties(topic_tree_tests PROPERTIES LABELS "unit")
