# libFuzzer harnesses of the scene and camera readers (configure with clang and -DHRAD_FUZZ=ON;
# scripts/fuzz.sh does). Each links the readers and the scene builder, nothing of VTK's rendering.
foreach(reader obj mtl mgf camera)
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cpp)
  target_link_libraries(${reader}_fuzzer PRIVATE hrad::io hrad_warnings)
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
