#include "io/reference_io.h"

#include <vtkCellArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <stdexcept>

namespace hrad {

void write_reference_vtp(const std::vector<ReferencePoint>& points, const std::filesystem::path& path,
                         const VtuOptions& options) {
  const auto n = static_cast<vtkIdType>(points.size());
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> positions;
  positions->SetDataTypeToDouble();
  vtkNew<vtkCellArray> vertices;
  auto radiosity = make_array("radiosity", 3, n), standard_error = make_array("stderr", 3, n);
  auto normal = make_array("normal", 3, n);
  vtkNew<vtkIntArray> patch, face;
  patch->SetName("patch_id");
  face->SetName("face_id");
  for (vtkIdType k = 0; k < n; ++k) {
    const ReferencePoint& p = points[k];
    const vtkIdType id = positions->InsertNextPoint(p.position.x, p.position.y, p.position.z);
    vertices->InsertNextCell(1, &id);
    radiosity->SetTuple3(k, p.radiosity.r, p.radiosity.g, p.radiosity.b);
    standard_error->SetTuple3(k, p.standard_error.r, p.standard_error.g, p.standard_error.b);
    normal->SetTuple3(k, p.normal.x, p.normal.y, p.normal.z);
    patch->InsertNextValue(p.patch);
    face->InsertNextValue(p.face);
  }
  poly->SetPoints(positions);
  poly->SetVerts(vertices);
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{radiosity, standard_error, patch, face, normal})
    poly->GetPointData()->AddArray(a);
  add_metadata(poly->GetFieldData(), options);
  write_poly_data(poly, path, options);
}

ReferenceFile read_reference_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such file");
  vtkNew<vtkXMLPolyDataReader> reader;
  const char* expected = ": not an hrad reference (.vtp with radiosity, stderr, patch_id, normal)";
  // Asked first, quietly: reading would print VTK's parser errors before ours.
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path.string() + expected);
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  vtkPointData* pd = poly->GetPointData();
  vtkDataArray *radiosity = pd->GetArray("radiosity"), *standard_error = pd->GetArray("stderr");
  vtkDataArray *patch = pd->GetArray("patch_id"), *normal = pd->GetArray("normal"), *face = pd->GetArray("face_id");
  if (reader->GetErrorCode() != 0 || !radiosity || !standard_error || !patch || !normal)
    throw std::runtime_error(path.string() + expected);
  ReferenceFile file;
  vtkFieldData* metadata = poly->GetFieldData();
  file.scene = metadata_value(metadata, "scene");
  file.scene_sha256 = metadata_value(metadata, "scene_sha256");
  file.curve_divisions = metadata_value(metadata, "curve_divisions");
  std::vector<ReferencePoint>& points = file.points;
  points.resize(poly->GetNumberOfPoints());
  for (vtkIdType k = 0; k < poly->GetNumberOfPoints(); ++k) {
    ReferencePoint& p = points[k];
    double x[3];
    poly->GetPoint(k, x);
    p.position = {x[0], x[1], x[2]};
    const double* n = normal->GetTuple3(k);
    p.normal = {n[0], n[1], n[2]};
    const double* b = radiosity->GetTuple3(k);
    p.radiosity = {b[0], b[1], b[2]};
    const double* s = standard_error->GetTuple3(k);
    p.standard_error = {s[0], s[1], s[2]};
    p.patch = static_cast<int>(patch->GetComponent(k, 0));
    if (face) p.face = static_cast<int>(face->GetComponent(k, 0));  // older references have none
  }
  return file;
}

std::vector<ReferencePoint> read_reference_vtp(const std::filesystem::path& path) {
  return read_reference_file(path).points;
}

}  // namespace hrad
