# Offscreen VTK pipelines for figures. Depends on solver/, never the other way round.
find_package(X11 REQUIRED)
add_library(vis
  display.cpp
  render.cpp
  plot.cpp
)
add_library(hrad::vis ALIAS vis)
target_include_directories(vis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vis
  PUBLIC hrad::solver VTK::CommonCore VTK::CommonDataModel
  PRIVATE hrad_warnings X11::X11
          VTK::FiltersGeometry VTK::ImagingCore VTK::IOImage VTK::IOXML
          VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::RenderingAnnotation
          VTK::InteractionStyle VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D
          VTK::RenderingContextOpenGL2)
vtk_module_autoinit(TARGETS vis MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle
                    VTK::RenderingContextOpenGL2)
