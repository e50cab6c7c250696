cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian's VTK config needs MPI::MPI_C.
project(hrad VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Warnings live in one interface target; no -ffast-math anywhere (it breaks NaN checks
# and the log-sum inequality that delta_ij >= 0 rests on).
add_library(hrad_warnings INTERFACE)
target_compile_options(hrad_warnings INTERFACE -Wall -Wextra)

# Sanitized builds (scripts/test.sh --sanitize, scripts/fuzz.sh) instrument every target of the
# project; the libraries hrad links (Embree, TBB, VTK) are Debian's, uninstrumented.
option(HRAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HRAD_FUZZ "Build the libFuzzer harnesses of fuzz/ alone (clang; implies HRAD_SANITIZE)" OFF)
if(HRAD_SANITIZE OR HRAD_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(HRAD_SANITIZED=1)  # tests that bound time leave that bound out
endif()
if(HRAD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(nlohmann_json 3 REQUIRED)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel IOXML IOImage FiltersGeometry ImagingCore ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle)

add_subdirectory(solver)
add_subdirectory(io)
if(HRAD_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(vis)
add_subdirectory(app)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
