#pragma once
// A solution as VTK XML files that ParaView opens as they are (docs/output.md lists every file,
// block and array): the leaves (.vtu), the whole hierarchy one level per block (.vtm), the links
// (.vtu), and collections of several files (.pvd time series, .vtm bundles).

#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io/vtu_writer.h"
#include "solver/solver.h"

class vtkUnstructuredGrid;

namespace hrad {

// One cell per leaf: VTK_TRIANGLE or VTK_QUAD, or VTK_POLYGON where a finer neighbour's vertices
// lie on its edges (T-vertices, kept in the cell so that nothing cracks). Points are shared
// within a patch. Cell data: the element arrays of docs/output.md; point data `radiosity`, the
// area-weighted mean of the leaves around a point, within its patch and across coplanar
// neighbours of the same material.
vtkSmartPointer<vtkUnstructuredGrid> leaves_grid(const Scene& scene, const Solution& solution);

// The elements of one level of the hierarchy, interior ones included, with the element arrays.
vtkSmartPointer<vtkUnstructuredGrid> level_grid(const Scene& scene, const Solution& solution, int level);

// One VTK_LINE per link, from the receiver's centroid to the source's; the links with a cluster
// end follow those between elements, from or to the centre of the cluster's bounds.
vtkSmartPointer<vtkUnstructuredGrid> links_grid(const Solution& solution);

// One VTK_VOXEL per cluster, its bounds, with its level, patches, area, radiosity and links.
vtkSmartPointer<vtkUnstructuredGrid> clusters_grid(const Solution& solution);

void write_leaves_vtu(const Scene& scene, const Solution& solution, const std::filesystem::path& path,
                      const VtuOptions& options = {});
void write_links_vtu(const Solution& solution, const std::filesystem::path& path, const VtuOptions& options = {});
// path.vtm with one block per level, "level 0", "level 1", ..., in the directory path.stem(),
// and with clustering a last block "clusters" (clusters_grid).
void write_hierarchy_vtm(const Scene& scene, const Solution& solution, const std::filesystem::path& path,
                         const VtuOptions& options = {});

struct CollectionEntry {
  std::string name;            // the block's name in a .vtm
  std::filesystem::path file;  // relative to the collection's directory
  double time = 0;             // the time step in a .pvd
};
// A .pvd time series, for ParaView's time slider.
void write_pvd(const std::filesystem::path& path, const std::vector<CollectionEntry>& entries);
// A .vtm with one named block per file (the comparison's bundle: one block per oracle).
void write_bundle_vtm(const std::filesystem::path& path, const std::vector<CollectionEntry>& entries);

}  // namespace hrad
