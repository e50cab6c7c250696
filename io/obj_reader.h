#pragma once
// Wavefront OBJ + MTL, the subset a radiosity scene needs: v, f, o, g, usemtl, mtllib; newmtl,
// Kd (reflectance), Ke (emitted radiance, E = pi * Ke). Texture, normal and display statements
// are ignored. Every error names the file and line.
//
// Written here rather than taken from tinyobjloader 2.0rc10 because that reader reads "nan" as
// 0, reports an out-of-range index at the file's last line and keeps no MTL line numbers.

#include <functional>
#include <istream>
#include <memory>
#include <string>

#include "solver/scene.h"

namespace hrad {

// An MTL file named by mtllib: its stream (null when it cannot be opened) and the name that
// error messages give it.
struct MtlSource {
  std::unique_ptr<std::istream> stream;
  std::string name;
};
using MtlOpener = std::function<MtlSource(const std::string& mtllib_name)>;

// name is the OBJ's name in error messages.
SceneInput read_obj(std::istream& obj, const std::string& name, const MtlOpener& open_mtl);

}  // namespace hrad
