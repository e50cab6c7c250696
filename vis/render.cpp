#include "vis/render.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif
#include <unistd.h>
#include <vtkActor.h>
#include <vtkActor2DCollection.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageAppend.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkLookupTable.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkScalarBarActor.h>
#include <vtkStringArray.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLMultiBlockDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "vis/display.h"

namespace hrad {

namespace {

// sRGB transfer curve (IEC 61966-2-1) of a linear value, clipped to [0, 1].
double srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

unsigned char byte(double unit) { return static_cast<unsigned char>(std::lround(255 * std::clamp(unit, 0.0, 1.0))); }

// Viridis (van der Walt and Smith, matplotlib), sampled at nine points.
constexpr std::array<std::array<double, 3>, 9> viridis = {{{0.267, 0.005, 0.329},
                                                           {0.279, 0.175, 0.483},
                                                           {0.230, 0.322, 0.546},
                                                           {0.173, 0.449, 0.558},
                                                           {0.128, 0.567, 0.551},
                                                           {0.158, 0.684, 0.502},
                                                           {0.369, 0.789, 0.383},
                                                           {0.678, 0.864, 0.190},
                                                           {0.993, 0.906, 0.144}}};

vtkNew<vtkLookupTable> viridis_table(std::pair<double, double> range, bool log_scale) {
  vtkNew<vtkLookupTable> table;
  const int n = 256;
  table->SetNumberOfTableValues(n);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1) * (viridis.size() - 1);
    const int k = std::min(static_cast<int>(t), static_cast<int>(viridis.size()) - 2);
    const double f = t - k;
    table->SetTableValue(i, viridis[k][0] * (1 - f) + viridis[k + 1][0] * f,
                         viridis[k][1] * (1 - f) + viridis[k + 1][1] * f,
                         viridis[k][2] * (1 - f) + viridis[k + 1][2] * f, 1);
  }
  if (log_scale) table->SetScaleToLog10();
  table->SetTableRange(range.first, range.second);
  return table;
}

std::string unit_of(const std::string& field) {
  static const std::map<std::string, std::string> units = {
      {"luminance", "W/unit^2"},      {"area", "unit^2"}, {"entropy", "bits"},
      {"mutual_information", "bits"}, {"delta", "bits"},  {"delta_density", "bits/unit^2"},
      {"oracle", "value / epsilon"},  {"level", "depth"}, {"n_links", "links"}};
  const auto it = units.find(field);
  return it == units.end() ? "" : it->second;
}

// A labelled colour bar beside the view, which gives it the room.
void add_colour_bar(vtkRenderer* view, vtkRenderer* beside, vtkScalarsToColors* table, const std::string& title,
                    int height) {
  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(table);
  bar->SetTitle(title.c_str());
  bar->SetNumberOfLabels(5);
  bar->SetPosition(0.05, 0.08);
  bar->SetWidth(0.6);
  bar->SetHeight(0.8);
  bar->UnconstrainedFontSizeOn();
  bar->GetTitleTextProperty()->SetFontSize(std::max(10, height / 40));
  bar->GetLabelTextProperty()->SetFontSize(std::max(9, height / 50));
  beside->AddActor2D(bar);
  view->SetViewport(0, 0, 0.82, 1);
  beside->SetViewport(0.82, 0, 1, 1);
}

std::string array_names(vtkDataSet* data) {
  std::string names;
  for (int k = 0; k < data->GetCellData()->GetNumberOfArrays(); ++k) {
    vtkDataArray* a = data->GetCellData()->GetArray(k);
    if (a && a->GetNumberOfComponents() == 1) names.append(names.empty() ? "" : ", ").append(a->GetName());
  }
  return names;
}

std::string field_string(vtkDataSet* data, const char* name) {
  auto* a = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfValues() == 1 ? a->GetValue(0) : "";
}

std::optional<Vec3> parse_vec3(const std::string& text) {
  std::istringstream in(text);
  Vec3 v;
  if (in >> v.x >> v.y >> v.z) return v;
  return std::nullopt;
}

}  // namespace

double automatic_exposure(vtkDataSet* leaves) {
  vtkDataArray* luminance = leaves->GetCellData()->GetArray("luminance");
  vtkDataArray* emission = leaves->GetCellData()->GetArray("emission");
  vtkDataArray* area = leaves->GetCellData()->GetArray("area");
  if (!luminance || !emission || !area) throw std::runtime_error("no radiosity arrays (luminance, emission, area)");
  double sum = 0, total = 0;
  for (vtkIdType c = 0; c < leaves->GetNumberOfCells(); ++c) {
    const double* e = emission->GetTuple3(c);
    if (e[0] > 0 || e[1] > 0 || e[2] > 0) continue;
    sum += area->GetComponent(c, 0) * luminance->GetComponent(c, 0) / std::numbers::pi;
    total += area->GetComponent(c, 0);
  }
  return sum > 0 ? 0.3 * total / sum : 1;
}

std::pair<double, double> field_range(vtkDataSet* leaves, const std::string& field, bool log_scale) {
  vtkDataArray* a = leaves->GetCellData()->GetArray(field.c_str());
  if (!a) throw std::runtime_error("no cell array '" + field + "'; there are: " + array_names(leaves));
  double low = INFINITY, high = -INFINITY;
  for (vtkIdType c = 0; c < a->GetNumberOfTuples(); ++c) {
    const double v = a->GetComponent(c, 0);
    if (log_scale && !(v > 0)) continue;
    low = std::min(low, v), high = std::max(high, v);
  }
  if (!(low <= high)) return {log_scale ? 1 : 0, 1};
  if (low == high) high = low + (log_scale ? low : 1);
  return {low, high};
}

std::optional<Camera> stored_camera(vtkDataSet* data) {
  const auto eye = parse_vec3(field_string(data, "camera_eye"));
  const auto direction = parse_vec3(field_string(data, "camera_direction"));
  const auto up = parse_vec3(field_string(data, "camera_up"));
  const std::string fov = field_string(data, "camera_fov");
  if (!eye || !direction || !up || fov.empty()) return std::nullopt;
  return Camera{*eye, *direction, *up, std::stod(fov), {}};
}

// In a sanitized build, what is allocated while a window is open is not checked for leaks: the
// OpenGL driver (Mesa, which VTK loads) keeps a few allocations until it is unloaded at exit,
// and by then LeakSanitizer can no longer name its library to suppress them by.
namespace {
#if defined(__SANITIZE_ADDRESS__)
void stop_leak_checks() { __lsan_disable(); }
void resume_leak_checks() { __lsan_enable(); }
#else
void stop_leak_checks() {}
void resume_leak_checks() {}
#endif
}  // namespace

OffscreenRenderer::OffscreenRenderer() {
  if (auto problem = display_problem()) throw std::runtime_error(*problem);
  stop_leak_checks();
  window_ = vtkSmartPointer<vtkRenderWindow>::New();
  window_->SetOffScreenRendering(1);
  window_->SetMultiSamples(0);
}

OffscreenRenderer::~OffscreenRenderer() {
  window_->Finalize();
  resume_leak_checks();
}

vtkSmartPointer<vtkImageData> OffscreenRenderer::render(vtkDataSet* leaves, const RenderOptions& o) {
  const bool shaded = o.field == "radiosity";
  vtkNew<vtkDataSetSurfaceFilter> surface;
  surface->SetInputData(leaves);
  surface->Update();
  vtkPolyData* poly = surface->GetOutput();

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();  // radiosity is the light: colours are shown as they are
  // A two-sided surface is two cells back to back; each is seen from its own side only. A
  // one-sided patch seen from behind shows what lies beyond it, as its light would.
  actor->GetProperty()->BackfaceCullingOn();
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0, 0, 0);
  renderer->AddActor(actor);
  vtkNew<vtkRenderer> bar_renderer;  // the colour bar beside the view, not over it
  bar_renderer->SetBackground(0, 0, 0);

  if (shaded) {
    vtkDataArray* cell_b = poly->GetCellData()->GetArray("radiosity");
    vtkDataArray* point_b = poly->GetPointData()->GetArray("radiosity");
    vtkDataArray* emission = poly->GetCellData()->GetArray("emission");
    if (!cell_b || !emission || (!o.flat && !point_b))
      throw std::runtime_error("no radiosity to shade (cell and point arrays 'radiosity', 'emission')");
    const double exposure = o.exposure.value_or(automatic_exposure(leaves)) / std::numbers::pi;
    auto colour = [&](const double* b, unsigned char* rgb) {
      for (int k = 0; k < 3; ++k) rgb[k] = byte(srgb(exposure * b[k]));
    };
    vtkNew<vtkUnsignedCharArray> display;
    display->SetName("display");
    display->SetNumberOfComponents(3);
    const vtkIdType cells = poly->GetNumberOfCells();
    if (o.flat) {
      display->SetNumberOfTuples(cells);
      for (vtkIdType c = 0; c < cells; ++c) colour(cell_b->GetTuple3(c), display->GetPointer(3 * c));
    } else {
      display->SetNumberOfTuples(poly->GetNumberOfPoints());
      for (vtkIdType p = 0; p < poly->GetNumberOfPoints(); ++p)
        colour(point_b->GetTuple3(p), display->GetPointer(3 * p));
    }
    // Emitters are clipped to white, whatever the exposure.
    for (vtkIdType c = 0; c < cells; ++c) {
      const double* e = emission->GetTuple3(c);
      if (!(e[0] > 0 || e[1] > 0 || e[2] > 0)) continue;
      if (o.flat) {
        std::fill_n(display->GetPointer(3 * c), 3, 255);
        continue;
      }
      vtkIdType n;
      const vtkIdType* ids;
      poly->GetCellPoints(c, n, ids);
      for (vtkIdType k = 0; k < n; ++k) std::fill_n(display->GetPointer(3 * ids[k]), 3, 255);
    }
    (o.flat ? static_cast<vtkDataSetAttributes*>(poly->GetCellData()) : poly->GetPointData())->SetScalars(display);
    mapper->SetScalarModeToDefault();
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    if (o.flat)
      mapper->SetScalarModeToUseCellData();
    else
      mapper->SetScalarModeToUsePointData();
  } else {
    const auto range = o.range.value_or(field_range(leaves, o.field, o.log_scale));
    auto table = viridis_table(range, o.log_scale);
    mapper->SetLookupTable(table);
    mapper->SetScalarModeToUseCellFieldData();
    mapper->SelectColorArray(o.field.c_str());
    mapper->SetScalarRange(range.first, range.second);
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
    if (o.scalar_bar) {
      const std::string unit = unit_of(o.field);
      add_colour_bar(renderer, bar_renderer, table,
                     o.field + (unit.empty() ? "" : " (" + unit + ")") + (o.log_scale ? ", log" : ""), o.height);
    }
  }
  if (o.points) {
    vtkDataArray* values = o.points->GetPointData()->GetArray(o.point_field.c_str());
    if (!values || values->GetNumberOfComponents() != 1)
      throw std::runtime_error("the points have no scalar array '" + o.point_field + "'");
    double reach = 0;
    for (vtkIdType k = 0; k < values->GetNumberOfTuples(); ++k)
      if (std::isfinite(values->GetComponent(k, 0))) reach = std::max(reach, std::fabs(values->GetComponent(k, 0)));
    reach = o.point_range.value_or(reach > 0 ? reach : 1);
    // Moreland's cool-warm map: a sign reads at once, and white is no error.
    vtkNew<vtkColorTransferFunction> diverging;
    diverging->SetColorSpaceToDiverging();
    diverging->AddRGBPoint(-reach, 0.230, 0.299, 0.754);
    diverging->AddRGBPoint(0, 0.865, 0.865, 0.865);
    diverging->AddRGBPoint(reach, 0.706, 0.016, 0.150);
    vtkNew<vtkPolyDataMapper> point_mapper;
    point_mapper->SetInputData(o.points);
    point_mapper->SetLookupTable(diverging);
    point_mapper->SetScalarModeToUsePointFieldData();
    point_mapper->SelectColorArray(o.point_field.c_str());
    point_mapper->SetScalarRange(-reach, reach);
    point_mapper->ScalarVisibilityOn();
    vtkNew<vtkActor> dots;
    dots->SetMapper(point_mapper);
    dots->GetProperty()->LightingOff();
    dots->GetProperty()->SetPointSize(std::max(4, o.height / 90));
    dots->GetProperty()->RenderPointsAsSpheresOn();
    renderer->AddActor(dots);
    if (o.scalar_bar && bar_renderer->GetActors2D()->GetNumberOfItems() == 0)
      add_colour_bar(renderer, bar_renderer, diverging, o.point_field, o.height);
  }
  if (o.edges) {
    actor->GetProperty()->EdgeVisibilityOn();
    actor->GetProperty()->SetEdgeColor(shaded ? 0.15 : 0.0, shaded ? 0.15 : 0.0, shaded ? 0.15 : 0.0);
    actor->GetProperty()->SetLineWidth(1);
  }
  if (!o.label.empty()) {
    vtkNew<vtkTextActor> text;
    text->SetInput(o.label.c_str());
    text->GetTextProperty()->SetFontSize(std::max(12, o.height / 28));
    text->GetTextProperty()->SetColor(1, 1, 1);
    text->GetTextProperty()->ShadowOn();
    text->GetTextProperty()->SetVerticalJustificationToTop();
    text->SetPosition(8, o.height - 8);
    renderer->AddActor2D(text);
  }

  vtkCamera* camera = renderer->GetActiveCamera();
  const std::optional<Camera> view = o.camera ? o.camera : stored_camera(leaves);
  if (view) {
    camera->SetPosition(view->eye.x, view->eye.y, view->eye.z);
    const Vec3 focus = view->eye + view->direction;
    camera->SetFocalPoint(focus.x, focus.y, focus.z);
    camera->SetViewUp(view->up.x, view->up.y, view->up.z);
    camera->SetViewAngle(view->vertical_fov_degrees);
    renderer->ResetCameraClippingRange();
  } else {
    renderer->ResetCamera();
  }
  renderer->UseFXAAOn();  // deterministic anti-aliasing, where multisampling depends on the driver

  vtkRenderWindow* window = window_;
  window->GetRenderers()->RemoveAllItems();
  window->SetSize(o.width, o.height);
  window->AddRenderer(renderer);
  if (bar_renderer->GetActors2D()->GetNumberOfItems() > 0) window->AddRenderer(bar_renderer);
  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(capture->GetOutput());
  window->GetRenderers()->RemoveAllItems();
  return image;
}

vtkSmartPointer<vtkImageData> tile(const std::vector<vtkSmartPointer<vtkImageData>>& panels, int columns) {
  // Images grow upwards: the first row goes on top.
  vtkNew<vtkImageAppend> rows;
  rows->SetAppendAxis(1);
  const int count = static_cast<int>(panels.size());
  const int row_count = (count + columns - 1) / columns;
  std::vector<vtkSmartPointer<vtkImageAppend>> keep;
  for (int row = row_count - 1; row >= 0; --row) {
    auto line = vtkSmartPointer<vtkImageAppend>::New();
    line->SetAppendAxis(0);
    for (int column = 0; column < columns && row * columns + column < count; ++column)
      line->AddInputData(panels[row * columns + column]);
    line->Update();
    rows->AddInputData(line->GetOutput());
    keep.push_back(line);
  }
  rows->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(rows->GetOutput());
  return image;
}

void write_png(vtkImageData* image, const std::filesystem::path& path) {
  std::string name = ".";  // appended: GCC 12 warns falsely (-Wrestrict) on "." + ...
  name.append(path.filename().string()).append(".partial-").append(std::to_string(::getpid())).append(".png");
  const std::filesystem::path tmp = path.parent_path() / name;
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(image);
  writer->Write();
  std::error_code ignored;
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(tmp)) {
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path.string() + ": cannot write PNG");
  }
  std::filesystem::rename(tmp, path);
}

vtkSmartPointer<vtkDataSet> read_leaves(const std::filesystem::path& given) {
  const std::filesystem::path path = std::filesystem::is_directory(given) ? given / "leaves.vtu" : given;
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such file");
  if (path.extension() == ".vtm") {
    auto bundle = read_bundle(path);
    if (bundle.empty()) throw std::runtime_error(path.string() + ": no blocks");
    return bundle.front().second;
  }
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  const std::string expected = path.string() + ": not a VTK unstructured grid with cells";
  // Asked first, quietly: reading would print VTK's parser errors before ours.
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(expected);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0 || reader->GetOutput()->GetNumberOfCells() == 0) throw std::runtime_error(expected);
  return vtkSmartPointer<vtkDataSet>(reader->GetOutput());
}

vtkSmartPointer<vtkPolyData> read_error_points(const std::filesystem::path& given, const std::string& field) {
  const std::string path = given.string();
  if (!std::filesystem::exists(given)) throw std::runtime_error(path + ": no such file");
  vtkNew<vtkXMLPolyDataReader> reader;
  const std::string expected = ": not the points of hrad error -o (a .vtp with the arrays kind and " + field + ")";
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + expected);
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* all = reader->GetOutput();
  vtkDataArray *kind = all->GetPointData()->GetArray("kind"), *value = all->GetPointData()->GetArray(field.c_str());
  if (reader->GetErrorCode() != 0 || !kind || !value) throw std::runtime_error(path + expected);
  vtkNew<vtkPoints> positions;
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkDoubleArray> kept;
  kept->SetName(field.c_str());
  for (vtkIdType k = 0; k < all->GetNumberOfPoints(); ++k) {
    if (kind->GetComponent(k, 0) != 0) continue;
    const vtkIdType id = positions->InsertNextPoint(all->GetPoint(k));
    vertices->InsertNextCell(1, &id);
    kept->InsertNextValue(value->GetComponent(k, 0));
  }
  auto points = vtkSmartPointer<vtkPolyData>::New();
  points->SetPoints(positions);
  points->SetVerts(vertices);
  points->GetPointData()->AddArray(kept);
  return points;
}

std::vector<std::pair<std::string, vtkSmartPointer<vtkDataSet>>> read_bundle(const std::filesystem::path& path) {
  vtkNew<vtkXMLMultiBlockDataReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path.string() + ": not a VTK multiblock file");
  reader->SetFileName(path.c_str());
  reader->Update();
  auto* blocks = vtkMultiBlockDataSet::SafeDownCast(reader->GetOutput());
  if (reader->GetErrorCode() != 0 || !blocks) throw std::runtime_error(path.string() + ": not a VTK multiblock file");
  std::vector<std::pair<std::string, vtkSmartPointer<vtkDataSet>>> result;
  for (unsigned k = 0; k < blocks->GetNumberOfBlocks(); ++k) {
    auto* data = vtkDataSet::SafeDownCast(blocks->GetBlock(k));
    if (!data) continue;
    const char* name = blocks->HasMetaData(k) ? blocks->GetMetaData(k)->Get(vtkCompositeDataSet::NAME()) : nullptr;
    result.emplace_back(name ? name : "block " + std::to_string(k), data);
  }
  return result;
}

}  // namespace hrad
