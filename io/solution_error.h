#pragma once
// A solution's error against the path-traced reference, at the reference's points.

#include <vtkUnstructuredGrid.h>

#include <array>
#include <map>
#include <vector>

#include "solver/reference.h"

namespace hrad {

struct ErrorMeasures {
  double rms = 0;   // sqrt(mean((Y_sol - Y_ref)^2) - mean(stderr_ref^2)) / mean(Y_ref): the reference's noise removed
  double bias = 0;  // mean(Y_sol - Y_ref) / mean(Y_ref)
};

struct SolutionError {
  ErrorMeasures flat, gouraud;  // luminance; cell values, and point data interpolated in the cell
  std::array<ErrorMeasures, 3> flat_channels{}, gouraud_channels{};  // R, G, B
  std::map<int, ErrorMeasures> flat_by_patch;                        // luminance, per patch
  int points = 0, located = 0;  // reference points, and those found in a leaf of their patch
};

// Each reference point is located in the leaves of its own patch (by position within the
// cell's plane polygon), never in a neighbouring patch's.
SolutionError solution_error(vtkUnstructuredGrid* leaves, const std::vector<ReferencePoint>& reference);

}  // namespace hrad
