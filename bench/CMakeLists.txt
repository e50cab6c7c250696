# Micro-benchmarks with Google Benchmark; built with the project, not run by ctest.
find_package(benchmark REQUIRED)
add_executable(hrad_benchmarks micro.cpp)
target_link_libraries(hrad_benchmarks PRIVATE hrad::solver hrad::io benchmark::benchmark hrad_warnings)
target_compile_definitions(hrad_benchmarks PRIVATE HRAD_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
