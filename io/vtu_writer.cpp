#include "io/vtu_writer.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <map>
#include <stdexcept>
#include <tuple>

#include "io/atomic_file.h"

namespace hrad {

vtkNew<vtkDoubleArray> make_array(const char* name, int components, vtkIdType tuples) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  return a;
}

void add_metadata(vtkFieldData* field, const VtuOptions& options) {
  for (const auto& [name, value] : options.metadata) {
    vtkNew<vtkStringArray> s;
    s->SetName(name.c_str());
    s->InsertNextValue(value);
    field->AddArray(s);
  }
}

std::string metadata_value(vtkFieldData* field, const std::string& name) {
  auto* value = field ? vtkStringArray::SafeDownCast(field->GetAbstractArray(name.c_str())) : nullptr;
  return value && value->GetNumberOfValues() == 1 ? value->GetValue(0) : "";
}

void write_grid(vtkUnstructuredGrid* grid, const std::filesystem::path& path, const VtuOptions& options) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    if (options.ascii) {
      writer->SetDataModeToAscii();
      writer->SetCompressorTypeToNone();
    } else {
      writer->SetDataModeToAppended();
      writer->EncodeAppendedDataOff();
      writer->SetCompressorTypeToZLib();
    }
    if (writer->Write() != 1 || writer->GetErrorCode() != 0)
      throw std::runtime_error(path.string() + ": cannot write VTK file");
  });
}

void write_poly_data(vtkPolyData* poly, const std::filesystem::path& path, const VtuOptions& options) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    if (options.ascii)
      writer->SetDataModeToAscii();
    else
      writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) throw std::runtime_error(path.string() + ": cannot write VTK file");
  });
}

void write_patches_vtu(const Scene& scene, const std::filesystem::path& path, const VtuOptions& options) {
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::map<std::tuple<double, double, double>, vtkIdType> point_id;  // shared corners, once each
  const auto cells = static_cast<vtkIdType>(scene.patches.size());
  auto reflectance = make_array("reflectance", 3, cells);
  auto emission = make_array("emission", 3, cells);
  auto area = make_array("area", 1, cells);
  auto normal = make_array("normal", 3, cells);
  vtkNew<vtkIntArray> patch_id, group_id, face_id;
  patch_id->SetName("patch_id");
  group_id->SetName("group_id");
  face_id->SetName("face_id");

  grid->Allocate(cells);
  for (vtkIdType c = 0; c < cells; ++c) {
    const Patch& p = scene.patches[c];
    vtkIdType ids[4];
    for (int k = 0; k < p.shape.count; ++k) {
      const Vec3& v = p.shape.vertex[k];
      auto [it, inserted] = point_id.emplace(std::tuple{v.x, v.y, v.z}, points->GetNumberOfPoints());
      if (inserted) points->InsertNextPoint(v.x, v.y, v.z);
      ids[k] = it->second;
    }
    grid->InsertNextCell(p.shape.count == 3 ? VTK_TRIANGLE : VTK_QUAD, p.shape.count, ids);
    const Material& m = scene.material(p);
    reflectance->SetTuple3(c, m.reflectance.r, m.reflectance.g, m.reflectance.b);
    emission->SetTuple3(c, m.emission.r, m.emission.g, m.emission.b);
    area->SetValue(c, p.area);
    normal->SetTuple3(c, p.normal.x, p.normal.y, p.normal.z);
    patch_id->InsertNextValue(static_cast<int>(c));
    group_id->InsertNextValue(p.group);
    face_id->InsertNextValue(p.face);
  }
  grid->SetPoints(points);
  for (vtkAbstractArray* a :
       std::initializer_list<vtkAbstractArray*>{reflectance, emission, area, normal, patch_id, group_id, face_id})
    grid->GetCellData()->AddArray(a);
  add_metadata(grid->GetFieldData(), options);
  write_grid(grid, path, options);
}

}  // namespace hrad
