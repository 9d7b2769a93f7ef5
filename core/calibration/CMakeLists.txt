# sortcell::calibration: the checkerboard calibration behind `sortcell calibrate` (camera
# extrinsic, view poses for object modelling). OpenCV is private to this library.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)

add_library(sortcell_calibration SHARED src/checkerboard.cpp)
add_library(sortcell::calibration ALIAS sortcell_calibration)
target_include_directories(sortcell_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_calibration
  PUBLIC sortcell::interfaces
  PRIVATE opencv_core opencv_imgproc opencv_calib3d)
set_target_properties(sortcell_calibration PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME calibration)
sortcell_target_defaults(sortcell_calibration)
install(TARGETS sortcell_calibration LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_executable(test_calibration tests/test_checkerboard.cpp tests/test_model_from_views.cpp)
  target_link_libraries(test_calibration PRIVATE sortcell_calibration sortcell_render sortcell_scene
                                                 doctest::doctest)
  sortcell_target_defaults(test_calibration)
  add_test(NAME calibration.unit COMMAND test_calibration "--test-case-exclude=model from views*")
  set_tests_properties(calibration.unit PROPERTIES LABELS unit)
  # Renders 16 views and builds two models: seconds.
  add_test(NAME calibration.model_from_views COMMAND test_calibration "--test-case=model from views*")
  set_tests_properties(calibration.model_from_views PROPERTIES LABELS "unit;slow")
endif()

# The command (core/cli) on rendered frames; the sortcell target is defined after this folder.
if(SORTCELL_BUILD_TESTS)
  add_test(NAME calibration.cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/calibrate_cli.sh $<TARGET_FILE:sortcell>)
  set_tests_properties(calibration.cli PROPERTIES LABELS unit)
endif()
