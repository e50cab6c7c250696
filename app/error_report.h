#pragma once
// A solution's error against a path-traced reference, as `hrad solve`, `compare` and `error`
// report it, and the check that both are of one scene: a reference of another scene, or of the
// same MGF scene tessellated otherwise, locates its points in the wrong faces or in none, and
// its figures then mean nothing (they read 0, as if exact).

#include <vtkUnstructuredGrid.h>

#include <string>

#include "io/mgf_reader.h"
#include "io/reference_io.h"
#include "io/solution_error.h"

class vtkFieldData;

namespace hrad {

// Which scene a file was made of, as the metadata records it (docs/output.md); a part that an
// older file does not record is "" and not compared.
struct SceneIdentity {
  std::string scene, sha256;
  std::string curve_divisions;  // MGF scenes alone
};
SceneIdentity scene_identity(const std::string& scene, const MgfOptions& mgf);  // a scene about to be read
SceneIdentity solution_identity(vtkFieldData* metadata);                        // a solution's file

// The reference at `path`, refused (naming it) where it is of another scene than `solution`'s.
ReferenceFile read_reference_for(const std::string& path, const SceneIdentity& solution);

// The error of leaves against the reference read from `path`, refused where none of its
// points lies in the leaves of its face.
SolutionError error_against(vtkUnstructuredGrid* leaves, const ReferenceFile& reference, const std::string& path);

// The summary's lines: the reference, then each reconstruction's rms and bias.
std::string describe_error(const SolutionError& e, const std::string& path);

}  // namespace hrad
