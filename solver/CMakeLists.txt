# The solver: scene model, ray casting, form factors, hierarchy and oracles. No VTK, no files.
add_library(solver
  polygon.cpp
  scene.cpp
  ray_caster.cpp
  form_factor.cpp
  hierarchy.cpp
  link.cpp
  information.cpp
  oracle.cpp
  oracles/transported_power.cpp
  oracles/kernel_smoothness.cpp
  oracles/received_smoothness.cpp
  oracles/transported_information.cpp
  oracles/information_smoothness.cpp
  oracles/mutual_information.cpp
  rows.cpp
  solver.cpp
  reference.cpp
)
add_library(hrad::solver ALIAS solver)
target_include_directories(solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(solver PUBLIC embree TBB::tbb PRIVATE hrad_warnings)
