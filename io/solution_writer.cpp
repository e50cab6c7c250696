#include "io/solution_writer.h"

#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <map>
#include <tuple>

namespace hrad {

void write_leaves_vtu(const Scene& scene, const Solution& solution, const std::filesystem::path& path,
                      const VtuOptions& options) {
  const auto& elements = solution.hierarchy.elements;
  std::vector<int> leaves;
  for (size_t e = 0; e < elements.size(); ++e)
    if (elements[e].is_leaf()) leaves.push_back(static_cast<int>(e));
  const auto cells = static_cast<vtkIdType>(leaves.size());

  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::map<std::tuple<int, double, double, double>, vtkIdType> point_id;  // shared within a patch
  auto radiosity = make_array("radiosity", 3, cells);
  radiosity->SetComponentName(0, "R");
  radiosity->SetComponentName(1, "G");
  radiosity->SetComponentName(2, "B");
  auto luminance = make_array("luminance", 1, cells);
  auto emission = make_array("emission", 3, cells);
  auto reflectance = make_array("reflectance", 3, cells);
  auto area = make_array("area", 1, cells);
  auto entropy = make_array("entropy", 1, cells);
  auto mutual_information = make_array("mutual_information", 1, cells);
  auto delta = make_array("delta", 1, cells);
  auto oracle = make_array("oracle", 1, cells);
  vtkNew<vtkIntArray> level, patch_id, element_id;
  level->SetName("level");
  patch_id->SetName("patch_id");
  element_id->SetName("element_id");

  grid->Allocate(cells);
  for (vtkIdType c = 0; c < cells; ++c) {
    const int e = leaves[c];
    const Element& el = elements[e];
    const Polygon& shape = el.surface.shape;
    vtkIdType ids[4];
    for (int k = 0; k < shape.count; ++k) {
      const Vec3& v = shape.vertex[k];
      auto [it, inserted] = point_id.emplace(std::tuple{el.surface.patch, v.x, v.y, v.z}, points->GetNumberOfPoints());
      if (inserted) points->InsertNextPoint(v.x, v.y, v.z);
      ids[k] = it->second;
    }
    grid->InsertNextCell(shape.count == 3 ? VTK_TRIANGLE : VTK_QUAD, shape.count, ids);
    radiosity->SetTuple3(c, el.radiosity.r, el.radiosity.g, el.radiosity.b);
    luminance->SetValue(c, hrad::luminance(el.radiosity));
    const Material& m = scene.material(scene.patches[el.surface.patch]);
    emission->SetTuple3(c, m.emission.r, m.emission.g, m.emission.b);
    reflectance->SetTuple3(c, m.reflectance.r, m.reflectance.g, m.reflectance.b);
    area->SetValue(c, el.surface.area);
    const ElementFields& f = solution.fields[e];
    entropy->SetValue(c, f.entropy);
    mutual_information->SetValue(c, f.mutual_information);
    delta->SetValue(c, f.delta);
    oracle->SetValue(c, f.oracle);
    level->InsertNextValue(el.level);
    patch_id->InsertNextValue(el.surface.patch);
    element_id->InsertNextValue(e);
  }
  grid->SetPoints(points);
  for (vtkAbstractArray* a :
       std::initializer_list<vtkAbstractArray*>{radiosity, luminance, emission, reflectance, area, level, patch_id,
                                                element_id, entropy, mutual_information, delta, oracle})
    grid->GetCellData()->AddArray(a);
  add_metadata(grid->GetFieldData(), options);
  write_grid(grid, path, options);
}

}  // namespace hrad
