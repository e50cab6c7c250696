#include "io/solution_error.h"

#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "solver/polygon.h"
#include "solver/reconstruction.h"

namespace hrad {

namespace {

struct Samples {
  std::vector<double> solution, reference, noise_variance;
  std::vector<int> point;  // index of each sample's reference point
};

double summed_squares(const Samples& s) {
  double sum = 0;
  for (size_t k = 0; k < s.reference.size(); ++k)
    sum += (s.solution[k] - s.reference[k]) * (s.solution[k] - s.reference[k]);
  return sum;
}

// The measures of all samples but `left_out` (none if -1).
ErrorMeasures measures(const Samples& s, int left_out = -1) {
  ErrorMeasures m;
  const double n = static_cast<double>(s.reference.size()) - (left_out >= 0);
  if (n <= 0) return m;
  double mean_ref = 0, mean_diff = 0, mean_sq = 0, mean_noise = 0, mean_noise2 = 0, largest = -1, sum_sq = 0;
  int largest_sample = -1;
  for (size_t k = 0; k < s.reference.size(); ++k) {
    if (static_cast<int>(k) == left_out) continue;
    const double d = s.solution[k] - s.reference[k], v = s.noise_variance[k];
    mean_ref += s.reference[k] / n, mean_diff += d / n, mean_sq += d * d / n;
    mean_noise += v / n, mean_noise2 += v * v / n;
    sum_sq += d * d;
    if (d * d > largest) largest = d * d, largest_sample = static_cast<int>(k);
  }
  if (!(mean_ref > 0)) return m;
  m.rms = std::sqrt(std::max(0.0, mean_sq - mean_noise)) / mean_ref;
  m.bias = mean_diff / mean_ref;
  m.resolution = std::sqrt(std::sqrt(2 * mean_noise2 / n)) / mean_ref;
  if (left_out < 0 && largest_sample >= 0 && n > 1) {
    m.largest_point = s.point[static_cast<size_t>(largest_sample)];
    m.largest_share = sum_sq > 0 ? largest / sum_sq : 0;
    m.rms_without_largest = measures(s, largest_sample).rms;
  }
  return m;
}

// The linear fits of the leaves' cell values, each leaf on its own face (or patch) and under
// its own cover (covered_by: absent from files of earlier versions, then none).
std::vector<LinearLeaf> fit_leaves(vtkUnstructuredGrid* leaves, vtkDataArray* face, vtkDataArray* radiosity,
                                   double slack) {
  vtkDataArray* covered_by = leaves->GetCellData()->GetArray("covered_by");
  std::vector<LeafValue> values(static_cast<size_t>(leaves->GetNumberOfCells()));
  for (vtkIdType c = 0; c < leaves->GetNumberOfCells(); ++c) {
    LeafValue& v = values[static_cast<size_t>(c)];
    vtkIdType n;
    const vtkIdType* ids;
    leaves->GetCellPoints(c, n, ids);
    for (vtkIdType k = 0; k < n; ++k) {
      const double* x = leaves->GetPoint(ids[k]);
      v.corners.push_back({x[0], x[1], x[2]});
    }
    v.face = static_cast<int>(face->GetComponent(c, 0));
    v.covered_by = covered_by ? static_cast<int>(covered_by->GetComponent(c, 0)) : -1;
    const double* b = radiosity->GetTuple3(c);
    v.radiosity = {b[0], b[1], b[2]};
  }
  return linear_fits(values, slack);
}

void add(Samples& s, double solution, double reference, double standard_error, int point) {
  s.solution.push_back(solution);
  s.reference.push_back(reference);
  s.noise_variance.push_back(standard_error * standard_error);
  s.point.push_back(point);
}

}  // namespace

SolutionError solution_error(vtkUnstructuredGrid* leaves, const std::vector<ReferencePoint>& reference) {
  vtkDataArray* patch_id = leaves->GetCellData()->GetArray("patch_id");
  vtkDataArray* cell_b = leaves->GetCellData()->GetArray("radiosity");
  vtkDataArray* point_b = leaves->GetPointData()->GetArray("radiosity");
  vtkDataArray* emission = leaves->GetCellData()->GetArray("emission");
  if (!patch_id || !cell_b || !point_b || !emission)
    throw std::runtime_error("the solution has no patch_id, emission and radiosity (cell and point) arrays");
  // A point is looked for in the leaves of its own input face, on its own side: the same faces
  // whether or not contacts cut the scene of the reference or of the solution. A reference
  // without faces (written before hrad had contacts) is matched by patch.
  vtkDataArray* face_id = leaves->GetCellData()->GetArray("face_id");
  const bool by_face =
      face_id && std::all_of(reference.begin(), reference.end(), [](const auto& p) { return p.face >= 0; });
  std::map<int, std::vector<vtkIdType>> cells_of;
  std::vector<Vec3> cell_normal(static_cast<size_t>(leaves->GetNumberOfCells()));
  for (vtkIdType c = 0; c < leaves->GetNumberOfCells(); ++c) {
    cells_of[static_cast<int>((by_face ? face_id : patch_id)->GetComponent(c, 0))].push_back(c);
    if (!by_face) continue;  // a patch has one side
    vtkIdType n;
    const vtkIdType* ids;
    leaves->GetCellPoints(c, n, ids);
    std::vector<Vec3> corners;
    for (vtkIdType k = 0; k < n; ++k) {
      const double* x = leaves->GetPoint(ids[k]);
      corners.push_back({x[0], x[1], x[2]});
    }
    cell_normal[static_cast<size_t>(c)] = newell_normal(corners);
  }

  // A point on a cell's edge may lie off it by rounding; one farther out lies where contacts
  // left the face unmodelled (at least their tolerance, 1e-3 of the diagonal, wide).
  double bounds[6];
  leaves->GetBounds(bounds);
  const double outside = 1e-5 * std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);

  const std::vector<LinearLeaf> fits = fit_leaves(leaves, by_face ? face_id : patch_id, cell_b, 1e-2 * outside);

  SolutionError e;
  e.points = static_cast<int>(reference.size());
  Samples flat, gouraud, linear, emitters;
  std::array<Samples, 3> flat_channel, gouraud_channel;
  std::map<int, Samples> flat_face, gouraud_face, linear_face;
  double leaked = 0;
  vtkNew<vtkGenericCell> cell;
  std::vector<double> weights(64);
  e.at_points.resize(reference.size());
  for (int point = 0; point < static_cast<int>(reference.size()); ++point) {
    const ReferencePoint& p = reference[static_cast<size_t>(point)];
    PointReconstruction& at = e.at_points[static_cast<size_t>(point)];
    const int key = by_face ? p.face : p.patch;
    const auto it = cells_of.find(key);
    if (it == cells_of.end()) continue;
    double x[3] = {p.position.x, p.position.y, p.position.z}, closest[3], pcoords[3], dist2 = 0;
    int sub = 0;
    vtkIdType best = -1;
    double best_distance = INFINITY;
    std::vector<double> best_weights;
    for (vtkIdType c : it->second) {
      if (by_face && dot(cell_normal[static_cast<size_t>(c)], p.normal) <= 0) continue;  // the other side
      leaves->GetCell(c, cell);
      if (static_cast<size_t>(cell->GetNumberOfPoints()) > weights.size()) weights.resize(cell->GetNumberOfPoints());
      const int inside = cell->EvaluatePosition(x, closest, sub, pcoords, dist2, weights.data());
      // Inside the cell's polygon first; the nearest cell of the patch for a point on an edge.
      const double distance = inside == 1 ? -1 : (inside == 0 ? dist2 : INFINITY);
      if (distance < best_distance) {
        best_distance = distance, best = c;
        best_weights.assign(weights.begin(), weights.begin() + cell->GetNumberOfPoints());
      }
      if (inside == 1) break;
    }
    if (best < 0) continue;
    if (best_distance > outside * outside) {  // in a part of the face the solution does not model
      ++e.outside_points;
      at.kind = PointKind::not_modelled;
      continue;
    }
    ++e.located;
    leaves->GetCell(best, cell);
    const double* b = cell_b->GetTuple3(best);
    const Rgb flat_b{b[0], b[1], b[2]};
    Rgb smooth_b;
    for (vtkIdType k = 0; k < cell->GetNumberOfPoints(); ++k) {
      const double* v = point_b->GetTuple3(cell->GetPointId(k));
      smooth_b += Rgb{v[0], v[1], v[2]} * best_weights[k];
    }
    const double linear_b = luminance(evaluate(fits[static_cast<size_t>(best)], flat_b, p.position));
    at = {PointKind::reflecting, luminance(flat_b), luminance(smooth_b), linear_b};
    // The reference's channels come from the same paths: their errors add linearly.
    const double se_luminance = luminance(p.standard_error);
    if (!is_black(
            Rgb{emission->GetComponent(best, 0), emission->GetComponent(best, 1), emission->GetComponent(best, 2)})) {
      add(emitters, luminance(flat_b), luminance(p.radiosity), se_luminance, point);
      at.kind = PointKind::emitter;
      continue;
    }
    if (is_black(p.radiosity) && is_black(p.standard_error)) {
      ++e.unreached_points;
      leaked += luminance(smooth_b);
      at.kind = PointKind::unreached;
      continue;
    }
    add(flat, luminance(flat_b), luminance(p.radiosity), se_luminance, point);
    add(gouraud, luminance(smooth_b), luminance(p.radiosity), se_luminance, point);
    add(linear, linear_b, luminance(p.radiosity), se_luminance, point);
    add(linear_face[key], linear_b, luminance(p.radiosity), se_luminance, point);
    add(flat_face[key], luminance(flat_b), luminance(p.radiosity), se_luminance, point);
    add(gouraud_face[key], luminance(smooth_b), luminance(p.radiosity), se_luminance, point);
    for (int c = 0; c < 3; ++c) {
      add(flat_channel[c], flat_b[c], p.radiosity[c], p.standard_error[c], point);
      add(gouraud_channel[c], smooth_b[c], p.radiosity[c], p.standard_error[c], point);
    }
  }
  e.flat = measures(flat);
  e.gouraud = measures(gouraud);
  e.linear = measures(linear);
  for (int c = 0; c < 3; ++c)
    e.flat_channels[c] = measures(flat_channel[c]), e.gouraud_channels[c] = measures(gouraud_channel[c]);
  for (const auto& [face, samples] : flat_face) {
    e.flat_by_face[face] = measures(samples);
    e.gouraud_by_face[face] = measures(gouraud_face.at(face));
    e.linear_by_face[face] = measures(linear_face.at(face));
    e.points_by_face[face] = static_cast<int>(samples.reference.size());
    for (auto [by_face, of_face, whole] : {std::tuple{&e.flat_by_face, &samples, &flat},
                                           {&e.gouraud_by_face, &gouraud_face.at(face), &gouraud},
                                           {&e.linear_by_face, &linear_face.at(face), &linear}}) {
      const double all = summed_squares(*whole);
      (*by_face)[face].share_of_squares = all > 0 ? summed_squares(*of_face) / all : 0;
    }
  }
  e.reflecting_points = static_cast<int>(flat.reference.size());
  e.emitters = measures(emitters);
  e.emitter_points = static_cast<int>(emitters.reference.size());
  double mean_reflected = 0;
  for (double r : flat.reference) mean_reflected += r / std::max<double>(1, e.reflecting_points);
  if (e.unreached_points > 0 && mean_reflected > 0) e.unreached_leak = leaked / e.unreached_points / mean_reflected;
  e.reflecting_mean = mean_reflected;
  return e;
}

std::vector<FaceShare> largest_faces(const SolutionError& error, Reconstruction reconstruction, std::size_t count) {
  const std::map<int, ErrorMeasures>& by_face = reconstruction == Reconstruction::flat      ? error.flat_by_face
                                                : reconstruction == Reconstruction::gouraud ? error.gouraud_by_face
                                                                                            : error.linear_by_face;
  std::vector<FaceShare> faces;
  for (const auto& [face, m] : by_face) faces.push_back({face, error.points_by_face.at(face), m.share_of_squares});
  std::stable_sort(faces.begin(), faces.end(),
                   [](const FaceShare& a, const FaceShare& b) { return a.share > b.share; });
  if (faces.size() > count) faces.resize(count);
  return faces;
}

void write_point_errors_vtp(const std::vector<ReferencePoint>& reference, const SolutionError& error,
                            const std::filesystem::path& path, const VtuOptions& options) {
  if (error.at_points.size() != reference.size())
    throw std::invalid_argument("write_point_errors_vtp: the error is of another reference");
  const auto n = static_cast<vtkIdType>(reference.size());
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> positions;
  positions->SetDataTypeToDouble();
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkIntArray> kind, face;
  kind->SetName("kind");
  face->SetName("face_id");
  const char* names[] = {"reference", "reference_stderr", "flat",          "gouraud",
                         "linear",    "error_flat",       "error_gouraud", "error_linear"};
  std::vector<vtkSmartPointer<vtkDoubleArray>> values;
  for (const char* name : names) {
    values.push_back(vtkSmartPointer<vtkDoubleArray>::New());
    values.back()->SetName(name);
    values.back()->SetNumberOfTuples(n);
  }
  const double per_mean = error.reflecting_mean > 0 ? 1 / error.reflecting_mean : NAN;
  for (vtkIdType k = 0; k < n; ++k) {
    const ReferencePoint& p = reference[static_cast<size_t>(k)];
    const PointReconstruction& at = error.at_points[static_cast<size_t>(k)];
    const vtkIdType id = positions->InsertNextPoint(p.position.x, p.position.y, p.position.z);
    vertices->InsertNextCell(1, &id);
    const double y = luminance(p.radiosity);
    const double row[] = {y,
                          luminance(p.standard_error),
                          at.flat,
                          at.gouraud,
                          at.linear,
                          (at.flat - y) * per_mean,
                          (at.gouraud - y) * per_mean,
                          (at.linear - y) * per_mean};
    for (size_t a = 0; a < values.size(); ++a) values[a]->SetValue(k, row[a]);
    kind->InsertNextValue(static_cast<int>(at.kind));
    face->InsertNextValue(p.face);
  }
  poly->SetPoints(positions);
  poly->SetVerts(vertices);
  for (const auto& a : values) poly->GetPointData()->AddArray(a);
  poly->GetPointData()->AddArray(kind);
  poly->GetPointData()->AddArray(face);
  add_metadata(poly->GetFieldData(), options);
  write_poly_data(poly, path, options);
}

}  // namespace hrad
