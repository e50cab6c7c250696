#pragma once
// The scenes of data/, compiled into the binary so that hrad runs from anywhere.

#include <span>
#include <string_view>

namespace hrad {

struct EmbeddedFile {
  std::string_view name;  // file name in data/, e.g. "cornell_box.obj"
  std::string_view text;
};

std::span<const EmbeddedFile> embedded_files();
const EmbeddedFile* find_embedded_file(std::string_view name);

}  // namespace hrad
