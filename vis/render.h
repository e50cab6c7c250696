#pragma once
// Offscreen figures of hrad's solutions through VTK: shaded radiosity as display colour, scalar
// fields as heat maps, element edges, and grids of panels with labels.

#include <vtkDataSet.h>
#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "solver/scene.h"

namespace hrad {

struct RenderOptions {
  std::string field = "radiosity";  // or any scalar cell array: luminance, level, entropy, delta_density, ...
  int width = 800, height = 800;
  bool flat = false;                               // radiosity: cell colours instead of Gouraud from the point data
  bool edges = false;                              // overlay the elements' edges
  bool log_scale = false;                          // heat maps: logarithmic colour scale
  bool scalar_bar = true;                          // heat maps: a labelled colour bar
  std::optional<double> exposure;                  // radiosity: multiplies B / pi; default automatic
  std::optional<std::pair<double, double>> range;  // heat maps: default the field's range
  std::optional<Camera> camera;                    // default: the file's camera, else a view of its bounds
  std::string label;                               // drawn in the top left corner
  // Points drawn over the surfaces as dots, coloured by a signed point array of theirs (the
  // errors of `hrad error -o`): blue below 0, white at 0, red above, saturated at
  // +-point_range (default: the largest |value|), with its colour bar.
  vtkSmartPointer<vtkPolyData> points;
  std::string point_field;
  std::optional<double> point_range;
};

// The automatic exposure: maps the area-weighted mean radiance B/pi (luminance) of the
// non-emitting leaves to 0.3 before the sRGB curve.
double automatic_exposure(vtkDataSet* leaves);
// The range of a scalar cell array (positive values only when for a log scale).
std::pair<double, double> field_range(vtkDataSet* leaves, const std::string& field, bool log_scale);
// The camera stored in a file's field data (camera_eye, camera_direction, camera_up, camera_fov).
std::optional<Camera> stored_camera(vtkDataSet* data);

// Renders to RGB images through one offscreen window (one X connection for any number of
// figures). Throws if the field does not exist, naming the arrays that do, or if no X display
// opens.
class OffscreenRenderer {
 public:
  OffscreenRenderer();
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
  vtkSmartPointer<vtkImageData> render(vtkDataSet* leaves, const RenderOptions& options);

 private:
  vtkSmartPointer<vtkRenderWindow> window_;
};

// Panels row by row, left to right, `columns` per row; all of one size.
vtkSmartPointer<vtkImageData> tile(const std::vector<vtkSmartPointer<vtkImageData>>& panels, int columns);

// Writes a PNG through a temporary file; throws naming the path on failure.
void write_png(vtkImageData* image, const std::filesystem::path& path);

// Reads the leaves of a .vtu, or of the first block of a .vtm; a folder stands for the
// leaves.vtu in it (hrad solve's output).
vtkSmartPointer<vtkDataSet> read_leaves(const std::filesystem::path& path);
// The points of `hrad error -o` that enter its statistics (kind 0, reflecting) with the named
// array, for RenderOptions::points: the others have no error to show. Throws naming the file.
vtkSmartPointer<vtkPolyData> read_error_points(const std::filesystem::path& path, const std::string& field);
// The blocks of a .vtm bundle with their names, in order.
std::vector<std::pair<std::string, vtkSmartPointer<vtkDataSet>>> read_bundle(const std::filesystem::path& path);

}  // namespace hrad
