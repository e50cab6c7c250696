# Offscreen VTK pipelines for figures. Depends on solver/, never the other way round.
find_package(X11 REQUIRED)
add_library(vis
  display.cpp
)
add_library(hrad::vis ALIAS vis)
target_include_directories(vis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vis
  PUBLIC hrad::solver
  PRIVATE hrad_warnings X11::X11
          VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
vtk_module_autoinit(TARGETS vis MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
