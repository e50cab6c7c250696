# Scene input (OBJ+MTL, MGF, OpenMesh formats, the embedded scenes of data/) and VTK XML output.
file(GLOB embedded_inputs CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/data/*.obj ${PROJECT_SOURCE_DIR}/data/*.mtl ${PROJECT_SOURCE_DIR}/data/*.mgf ${PROJECT_SOURCE_DIR}/data/*.camera)
string(REPLACE ";" "|" embedded_list "${embedded_inputs}")
set(embedded_source ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp)
add_custom_command(
  OUTPUT ${embedded_source}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${embedded_list}" -DOUTPUT=${embedded_source}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_files.cmake
  DEPENDS ${embedded_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/embed_files.cmake
  COMMENT "Embedding the scenes of data/"
  VERBATIM)

add_library(io
  obj_reader.cpp
  mgf_reader.cpp
  mgf_shapes.cpp
  cie_color.cpp
  scene_reader.cpp
  atomic_file.cpp
  vtu_writer.cpp
  solution_writer.cpp
  sha256.cpp
  reference_io.cpp
  solution_error.cpp
  ${embedded_source}
)
add_library(hrad::io ALIAS io)
target_include_directories(io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(io
  PUBLIC hrad::solver VTK::CommonCore VTK::CommonDataModel
  PRIVATE hrad_warnings OpenMeshCore VTK::IOXML OpenSSL::Crypto)
