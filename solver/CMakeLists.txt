# The solver: scene model, ray casting, form factors, hierarchy, oracles and the two methods
# (hr/: link hierarchical radiosity; hmcr/: hierarchical Monte Carlo radiosity). No VTK, no files.
# An oracle is one file in oracles/ (see the README), picked up here without a list.
file(GLOB oracle_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oracles/*.cpp)
add_library(solver
  polygon.cpp
  scene.cpp
  contacts.cpp
  ray_caster.cpp
  form_factor.cpp
  hierarchy.cpp
  cluster.cpp
  cluster_tree.cpp
  link.cpp
  information.cpp
  fields.cpp
  oracle.cpp
  ${oracle_sources}
  epsilon_search.cpp
  solver.cpp
  reference.cpp
  reconstruction.cpp
  hr/refiner.cpp
  hr/gatherer.cpp
  hr/rows.cpp
  hr/link_hr.cpp
  hmcr/hmcr.cpp
)
add_library(hrad::solver ALIAS solver)
target_include_directories(solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(solver PUBLIC embree TBB::tbb PRIVATE hrad_warnings)
