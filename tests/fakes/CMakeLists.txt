# Test doubles for the kernel's error paths; never installed, never on the default path.
set(fake_dir "${CMAKE_BINARY_DIR}/tests/plugins")
foreach(fake IN ITEMS scene_source recogniser speech rule_matcher language joint_bus)
  sortcell_add_plugin(fake_${fake} SOURCES fake_${fake}.cpp OUTPUT_DIRECTORY "${fake_dir}" NO_INSTALL)
endforeach()

function(broken_plugin name magic abi size)
  sortcell_add_plugin(${name} SOURCES broken.cpp OUTPUT_DIRECTORY "${fake_dir}/broken" NO_INSTALL)
  target_compile_definitions(sortcell_plugin_${name} PRIVATE
    BROKEN_MAGIC=${magic} BROKEN_ABI=${abi} BROKEN_SIZE=${size} BROKEN_NAME="${name}")
endfunction()
broken_plugin(broken_abi 0x5343504cu 999 "sizeof(::sortcell::PluginDescriptor)")
broken_plugin(broken_magic 0xdeadbeefu 1 "sizeof(::sortcell::PluginDescriptor)")
broken_plugin(broken_size 0x5343504cu 1 8)
sortcell_add_plugin(broken_nosymbol SOURCES broken.cpp OUTPUT_DIRECTORY "${fake_dir}/broken" NO_INSTALL)
target_compile_definitions(sortcell_plugin_broken_nosymbol PRIVATE BROKEN_NO_SYMBOL)
set(SORTCELL_FAKE_PLUGIN_DIR "${fake_dir}" PARENT_SCOPE)
