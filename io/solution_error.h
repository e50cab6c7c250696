#pragma once
// A solution's error against the path-traced reference, at the reference's points.

#include <vtkUnstructuredGrid.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "io/vtu_writer.h"
#include "solver/reference.h"

namespace hrad {

struct ErrorMeasures {
  double rms = 0;   // sqrt(mean((Y_sol - Y_ref)^2) - mean(stderr_ref^2)) / mean(Y_ref): the reference's noise removed
  double bias = 0;  // mean(Y_sol - Y_ref) / mean(Y_ref)
  // The smallest rms the reference resolves: removing its noise leaves a mean square uncertain
  // by sqrt(2 mean(stderr_ref^4) / N) (Gaussian noise, N points), here as an rms by mean(Y_ref).
  // An rms below it is within the reference's noise; one whose mean square falls below 0 reads 0.
  double resolution = 0;
  // The point whose squared error is largest (an index into the reference), its share of the
  // summed squared error, and the rms of the other points: one point beside a lamp's bulb held
  // 98% of RenderPark's office's flat error, whose rms read 60% with it and 9% without.
  int largest_point = -1;
  double largest_share = 0;
  double rms_without_largest = 0;
  // Per face: its part of the summed squared error over every face (1 for the whole).
  double share_of_squares = 1;
};

// What became of one reference point: where it lay, and what each reconstruction puts there.
enum class PointKind : int {
  reflecting = 0,    // in the statistics
  emitter = 1,       // on an emitting leaf
  unreached = 2,     // no path of the reference found light there
  not_modelled = 3,  // in a part of its face that contacts left out
  not_located = 4,   // in no leaf of its face (another scene, or a face the solution lacks)
};
struct PointReconstruction {
  PointKind kind = PointKind::not_located;
  double flat = NAN, gouraud = NAN, linear = NAN;  // luminance, NaN where not located
};

// The statistics are of reflected light: points on emitting patches (whose E is known exactly
// and, being about a hundred times brighter, would swell the mean that normalises every error)
// and points that no light reaches are reported apart.
struct SolutionError {
  // Luminance: cell values; point data interpolated in the cell; the cell's linear fit
  // (reconstruction.h).
  ErrorMeasures flat, gouraud, linear;
  std::array<ErrorMeasures, 3> flat_channels{}, gouraud_channels{};  // R, G, B
  // Per input face (per patch for a reference without faces), normalised by the face's own
  // mean: how wrong each face is.
  std::map<int, ErrorMeasures> flat_by_face, gouraud_by_face, linear_by_face;
  std::map<int, int> points_by_face;
  int points = 0, located = 0;  // reference points, and those found in a leaf of their face
  int reflecting_points = 0;    // located, not on an emitter, reached by light: the statistics above
  ErrorMeasures emitters;       // flat luminance at the points on emitters, by their own mean
  int emitter_points = 0;
  // Points where no path of the reference found light (under a block, above the light):
  // what the solution puts there is leaked light, as a fraction of the reflecting points' mean.
  int unreached_points = 0;
  double unreached_leak = 0;
  // Points in parts of their face that the solution does not model (where contacts cut away
  // what no light reaches): not located, so not in any statistic.
  int outside_points = 0;
  std::vector<PointReconstruction> at_points;  // per reference point, in its order
  double reflecting_mean = 0;                  // of the reference's luminance at the reflecting points
};

// Each reference point is located in the leaves of its own face and side (by position within
// the cell's plane polygon), never in a neighbouring face's.
SolutionError solution_error(vtkUnstructuredGrid* leaves, const std::vector<ReferencePoint>& reference);

// The faces that hold most of a reconstruction's summed squared error at the reflecting points
// (ErrorMeasures::share_of_squares), largest first, at most `count`: a face, its points, and its
// share. A global rms hides whether its error is spread or sits on a few faces (one point by a
// lamp's bulb).
struct FaceShare {
  int face = -1, points = 0;
  double share = 0;
};
enum class Reconstruction { flat, gouraud, linear };
std::vector<FaceShare> largest_faces(const SolutionError& error, Reconstruction reconstruction, std::size_t count);

// The reference's points with what the solution puts there, to see where its error sits (in
// ParaView, over the leaves): point data `reference` and `reference_stderr` (luminance), `flat`,
// `gouraud` and `linear` (the solution's luminance), `error_flat`, `error_gouraud` and
// `error_linear` (the solution less the reference, over the reflecting points' mean reference
// luminance: their rms, the reference's noise removed, is the reported rms), `kind`
// (PointKind) and `face_id`. Throws naming the path on failure.
void write_point_errors_vtp(const std::vector<ReferencePoint>& reference, const SolutionError& error,
                            const std::filesystem::path& path, const VtuOptions& options = {});

}  // namespace hrad
