# The hrad command line: wires solver/, io/ and vis/ together.
add_library(app
  info_command.cpp
  solve_command.cpp
  run_metadata.cpp
  error_report.cpp
  render_command.cpp
  compare_command.cpp
  reference_command.cpp
  bench_command.cpp
  run_control.cpp
)
add_library(hrad::app ALIAS app)
target_include_directories(app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(app PUBLIC HRAD_VERSION="${PROJECT_VERSION}")
target_link_libraries(app PUBLIC hrad::solver hrad::io hrad::vis CLI11::CLI11 PRIVATE hrad_warnings VTK::IOXML nlohmann_json::nlohmann_json)

add_executable(hrad main.cpp)
# Sanitized builds keep AddressSanitizer's own operator new, which checks that new and delete pair.
if(NOT HRAD_SANITIZE)
  target_sources(hrad PRIVATE huge_pages.cpp)
endif()
target_link_libraries(hrad PRIVATE hrad::app hrad_warnings)
