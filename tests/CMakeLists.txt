find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(hrad_tests
  support.cpp
  polygon_test.cpp
  reconstruction_test.cpp
  scene_test.cpp
  contacts_test.cpp
  obj_reader_test.cpp
  form_factor_test.cpp
  ray_caster_test.cpp
  vtu_writer_test.cpp
  cli_test.cpp
  display_test.cpp
  solver_test.cpp
  epsilon_search_test.cpp
  hard_cases_test.cpp
  row_corrections_test.cpp
  cluster_test.cpp
  output_test.cpp
  vis_test.cpp
  reference_test.cpp
  hmcr_test.cpp
  oracle_test.cpp
  mgf_reader_test.cpp
  run_control_test.cpp
  fuzz_regression_test.cpp
)
target_link_libraries(hrad_tests PRIVATE
  hrad::app GTest::gtest GTest::gmock GTest::gtest_main hrad_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage VTK::ImagingCore)
target_compile_definitions(hrad_tests PRIVATE
  HRAD_EXECUTABLE="$<TARGET_FILE:hrad>"
  HRAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HRAD_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_dependencies(hrad_tests hrad)
gtest_discover_tests(hrad_tests DISCOVERY_TIMEOUT 60)
