#pragma once
// VTK XML unstructured grids (.vtu) that ParaView opens as they are.

#include <vtkDoubleArray.h>
#include <vtkNew.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "solver/scene.h"

class vtkFieldData;
class vtkPolyData;
class vtkUnstructuredGrid;

namespace hrad {

struct VtuOptions {
  bool ascii = false;  // default: binary appended, zlib-compressed
  // Run metadata, stored as string field data (name, value).
  std::vector<std::pair<std::string, std::string>> metadata;
};

// One cell per patch (VTK_TRIANGLE or VTK_QUAD), with cell data reflectance (3), emission (3,
// W/unit^2), area (unit^2), normal (3), patch_id and group_id. Throws naming the path on failure.
vtkNew<vtkDoubleArray> make_array(const char* name, int components, vtkIdType tuples);
void add_metadata(vtkFieldData* field, const VtuOptions& options);
// The value add_metadata stored under name, or "" (files from versions that did not store it).
std::string metadata_value(vtkFieldData* field, const std::string& name);
// Writes grid to path through a temporary file; throws naming the path on failure.
void write_grid(vtkUnstructuredGrid* grid, const std::filesystem::path& path, const VtuOptions& options);
// The same for points (.vtp): the reference, and the error at its points.
void write_poly_data(vtkPolyData* poly, const std::filesystem::path& path, const VtuOptions& options);

void write_patches_vtu(const Scene& scene, const std::filesystem::path& path, const VtuOptions& options = {});

}  // namespace hrad
