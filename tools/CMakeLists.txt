# Tools that produce bundled data (run by scripts/, results committed).
add_executable(sortcell_make_fruit_models make_fruit_models.cpp)
target_link_libraries(sortcell_make_fruit_models PRIVATE sortcell_render sortcell_scene)
sortcell_target_defaults(sortcell_make_fruit_models)
