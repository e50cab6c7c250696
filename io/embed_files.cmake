# Writes OUTPUT, a C++ source defining hrad::embedded_files() from the files in INPUTS.
# INPUTS is '|'-separated: a ';' list would be split on the command line.
string(REPLACE "|" ";" INPUTS "${INPUTS}")
set(body "")
foreach(input IN LISTS INPUTS)
  get_filename_component(name "${input}" NAME)
  file(READ "${input}" text)
  string(APPEND body "    {\"${name}\", R\"hrad_embedded(${text})hrad_embedded\"},\n")
endforeach()
file(WRITE "${OUTPUT}.tmp" "// Generated from data/ by io/embed_files.cmake; do not edit.
#include \"io/embedded_scenes.h\"

#include <array>

namespace hrad {

namespace {
constexpr EmbeddedFile files[] = {
${body}};
}  // namespace

std::span<const EmbeddedFile> embedded_files() { return files; }

const EmbeddedFile* find_embedded_file(std::string_view name) {
  for (const EmbeddedFile& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace hrad
")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
