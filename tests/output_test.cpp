// The output contract (docs/output.md): every file read back with VTK's own readers and checked
// against the solver's state; the leaves' mesh has no duplicated points and no cracks; the
// documentation names exactly the arrays written; ParaView opens the files where it is installed.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkGenericCell.h>
#include <vtkInformation.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLMultiBlockDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "io/solution_writer.h"
#include "solver/ray_caster.h"
#include "solver/reconstruction.h"
#include "solver/scene.h"
#include "tests/support.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& path) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0) << path;
  return reader->GetOutput();
}

std::string field_string(vtkUnstructuredGrid* grid, const char* name) {
  auto* a = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfValues() == 1 ? a->GetValue(0) : "";
}

// One refined Cornell box solution for the suite.
class Output : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(test::cornell_box());
    caster_ = new RayCaster(*scene_);
    SolveOptions o;
    o.oracle = "mi";
    o.eps = 1e-4;
    solution_ = new Solution(solve(*scene_, *caster_, o));
  }
  static void TearDownTestSuite() {
    delete solution_;
    delete caster_;
    delete scene_;
  }
  static VtuOptions options(bool ascii = false) { return {.ascii = ascii, .metadata = {{"oracle", "mi"}}}; }

  static Scene* scene_;
  static RayCaster* caster_;
  static Solution* solution_;
  test::TempDir dir_;
};
Scene* Output::scene_ = nullptr;
RayCaster* Output::caster_ = nullptr;
Solution* Output::solution_ = nullptr;

// The element arrays of a grid whose cell c is element element_id[c], against the solution.
void expect_element_arrays(vtkUnstructuredGrid* grid, const Scene& scene, const Solution& s) {
  auto* cd = grid->GetCellData();
  for (const char* name : {"radiosity", "emission", "reflectance"}) {
    ASSERT_NE(cd->GetArray(name), nullptr) << name;
    EXPECT_EQ(cd->GetArray(name)->GetNumberOfComponents(), 3) << name;
  }
  EXPECT_STREQ(cd->GetArray("radiosity")->GetComponentName(0), "R");
  EXPECT_STREQ(cd->GetArray("radiosity")->GetComponentName(2), "B");
  std::vector<int> n_links(s.hierarchy.elements.size(), 0);
  for (const Link& l : s.links) ++n_links[l.receiver];
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    const int e = static_cast<int>(cd->GetArray("element_id")->GetComponent(c, 0));
    const Element& el = s.hierarchy.elements.at(e);
    const ElementFields& f = s.fields[e];
    const Material& m = scene.material(scene.patches[el.surface.patch]);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(cd->GetArray("radiosity")->GetComponent(c, k), el.radiosity[k]);
      ASSERT_EQ(cd->GetArray("emission")->GetComponent(c, k), m.emission[k]);
      ASSERT_EQ(cd->GetArray("reflectance")->GetComponent(c, k), m.reflectance[k]);
    }
    const std::map<std::string, double> expected = {{"luminance", luminance(el.radiosity)},
                                                    {"area", el.surface.area},
                                                    {"level", el.level},
                                                    {"patch_id", el.surface.patch},
                                                    {"parent_id", el.parent},
                                                    {"n_links", n_links[e]},
                                                    {"entropy", f.entropy},
                                                    {"mutual_information", f.mutual_information},
                                                    {"delta", f.delta},
                                                    {"delta_density", f.delta / el.surface.area},
                                                    {"oracle", f.oracle}};
    for (const auto& [name, value] : expected) {
      ASSERT_NE(cd->GetArray(name.c_str()), nullptr) << name;
      ASSERT_EQ(cd->GetArray(name.c_str())->GetNumberOfComponents(), 1) << name;
      ASSERT_EQ(cd->GetArray(name.c_str())->GetComponent(c, 0), value) << name << " of element " << e;
    }
  }
}

TEST_F(Output, LeavesRoundTrip) {
  for (bool ascii : {false, true}) {
    const fs::path path = dir_.path() / (ascii ? "ascii.vtu" : "leaves.vtu");
    write_leaves_vtu(*scene_, *solution_, path, options(ascii));
    auto grid = read_vtu(path);
    ASSERT_EQ(grid->GetNumberOfCells(), solution_->stats.leaves);
    expect_element_arrays(grid, *scene_, *solution_);
    std::set<int> seen;
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
      seen.insert(static_cast<int>(grid->GetCellData()->GetArray("element_id")->GetComponent(c, 0)));
    EXPECT_EQ(static_cast<int>(seen.size()), solution_->stats.leaves);  // every leaf once
    auto* point_radiosity = grid->GetPointData()->GetArray("radiosity");
    ASSERT_NE(point_radiosity, nullptr);
    EXPECT_EQ(point_radiosity->GetNumberOfTuples(), grid->GetNumberOfPoints());
    EXPECT_EQ(field_string(grid, "oracle"), "mi");
    std::ifstream in(path);
    std::string head(600, '\0');
    in.read(head.data(), 600);
    EXPECT_THAT(head, HasSubstr(ascii ? "format=\"ascii\"" : "vtkZLibDataCompressor"));
  }
}

TEST_F(Output, GouraudRadiosityIsTheAreaWeightedMeanOfTheLeavesLinearFitsAround) {
  auto grid = leaves_grid(*scene_, *solution_);
  auto* cell = grid->GetCellData()->GetArray("radiosity");
  auto* area = grid->GetCellData()->GetArray("area");
  auto* patch = grid->GetCellData()->GetArray("patch_id");
  auto* face = grid->GetCellData()->GetArray("face_id");
  std::vector<LeafValue> values(static_cast<size_t>(grid->GetNumberOfCells()));
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    for (vtkIdType k = 0; k < n; ++k) {
      const double* x = grid->GetPoint(ids[k]);
      values[c].corners.push_back({x[0], x[1], x[2]});
    }
    values[c].face = static_cast<int>(face->GetComponent(c, 0));
    values[c].radiosity = {cell->GetComponent(c, 0), cell->GetComponent(c, 1), cell->GetComponent(c, 2)};
  }
  const std::vector<LinearLeaf> fits = linear_fits(values, 1e-9 * scene_->bounds.diagonal());
  std::vector<double> sum(grid->GetNumberOfPoints(), 0), weight(grid->GetNumberOfPoints(), 0);
  std::vector<int> point_patch(grid->GetNumberOfPoints(), -1);
  int sloped = 0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    sloped += length(fits[c].gradient[1]) > 0;
    for (vtkIdType k = 0; k < n; ++k) {
      sum[ids[k]] += area->GetComponent(c, 0) * evaluate(fits[c], values[c].radiosity, values[c].corners[k]).g;
      weight[ids[k]] += area->GetComponent(c, 0);
      point_patch[ids[k]] = static_cast<int>(patch->GetComponent(c, 0));
    }
  }
  EXPECT_GT(sloped, grid->GetNumberOfCells() / 2);
  // The back wall is one patch with no coplanar neighbour: its points average its own leaves only.
  int back_wall = -1;
  for (const Patch& p : scene_->patches)
    if (scene_->groups[p.group] == "back_wall") back_wall = p.patch;
  ASSERT_GE(back_wall, 0);
  int checked = 0;
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p) {
    if (point_patch[p] != back_wall) continue;
    ASSERT_NEAR(grid->GetPointData()->GetArray("radiosity")->GetComponent(p, 1), sum[p] / weight[p],
                1e-12 * sum[p] / weight[p]);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST_F(Output, LeavesShareTheirPointsAndDoNotCrack) {
  auto grid = leaves_grid(*scene_, *solution_);
  auto* patch = grid->GetCellData()->GetArray("patch_id");
  // Per edge, its uses and the patch of the cells using it; per patch and place, one point.
  std::map<std::pair<vtkIdType, vtkIdType>, std::pair<int, int>> edge_uses;
  std::map<std::tuple<int, double, double, double>, vtkIdType> point_at;
  int polygons = 0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    polygons += grid->GetCellType(c) == VTK_POLYGON;
    const int own = static_cast<int>(patch->GetComponent(c, 0));
    for (vtkIdType k = 0; k < n; ++k) {
      double x[3];
      grid->GetPoint(ids[k], x);
      const auto [it, inserted] = point_at.emplace(std::tuple{own, x[0], x[1], x[2]}, ids[k]);
      EXPECT_EQ(it->second, ids[k]) << "two points of patch " << own << " at one place";
      const vtkIdType a = ids[k], b = ids[(k + 1) % n];
      auto& use = edge_uses[{std::min(a, b), std::max(a, b)}];
      ++use.first;
      use.second = own;
    }
  }
  EXPECT_GT(polygons, 0) << "a refined mesh has T-vertices to show";
  // Every edge is used twice, but for those on its patch's boundary.
  auto on_boundary = [&](vtkIdType a, vtkIdType b, int own) {
    const Polygon& shape = scene_->patches[own].shape;
    double pa[3], pb[3];
    grid->GetPoint(a, pa);
    grid->GetPoint(b, pb);
    const Vec3 va{pa[0], pa[1], pa[2]}, vb{pb[0], pb[1], pb[2]};
    for (int k = 0; k < shape.count; ++k) {
      const Vec3 &s = shape.vertex[k], &t = shape.vertex[(k + 1) % shape.count];
      const double scale = length(t - s);
      if (length(cross(t - s, va - s)) <= 1e-9 * scale * scale && length(cross(t - s, vb - s)) <= 1e-9 * scale * scale)
        return true;
    }
    return false;
  };
  int interior = 0;
  for (const auto& [edge, use] : edge_uses) {
    ASSERT_LE(use.first, 2) << edge.first << "-" << edge.second << " patch " << use.second;
    if (use.first == 1) {
      ASSERT_TRUE(on_boundary(edge.first, edge.second, use.second))
          << "crack at edge " << edge.first << "-" << edge.second;
    } else {
      ++interior;
    }
  }
  EXPECT_GT(interior, solution_->stats.leaves);
}

TEST_F(Output, HierarchyRoundTrip) {
  const fs::path path = dir_.path() / "hierarchy.vtm";
  write_hierarchy_vtm(*scene_, *solution_, path, options());
  vtkNew<vtkXMLMultiBlockDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto* blocks = vtkMultiBlockDataSet::SafeDownCast(reader->GetOutput());
  ASSERT_NE(blocks, nullptr);
  int deepest = 0;
  for (const Element& e : solution_->hierarchy.elements) deepest = std::max(deepest, e.level);
  ASSERT_EQ(static_cast<int>(blocks->GetNumberOfBlocks()), deepest + 1);
  vtkIdType cells = 0;
  for (unsigned level = 0; level < blocks->GetNumberOfBlocks(); ++level) {
    EXPECT_EQ(std::string(blocks->GetMetaData(level)->Get(vtkCompositeDataSet::NAME())),
              "level " + std::to_string(level));
    auto* grid = vtkUnstructuredGrid::SafeDownCast(blocks->GetBlock(level));
    ASSERT_NE(grid, nullptr);
    expect_element_arrays(grid, *scene_, *solution_);
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
      ASSERT_EQ(grid->GetCellData()->GetArray("level")->GetComponent(c, 0), level);
    EXPECT_EQ(field_string(grid, "oracle"), "mi");
    cells += grid->GetNumberOfCells();
  }
  EXPECT_EQ(cells, solution_->stats.elements);  // interior elements included
}

TEST_F(Output, LinksRoundTrip) {
  const fs::path path = dir_.path() / "links.vtu";
  write_links_vtu(*solution_, path, options());
  auto grid = read_vtu(path);
  ASSERT_EQ(grid->GetNumberOfCells(), solution_->stats.links);
  auto* cd = grid->GetCellData();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    ASSERT_EQ(grid->GetCellType(c), VTK_LINE);
    const Link& l = solution_->links[c];
    const std::map<std::string, double> expected = {{"form_factor", l.form_factor},
                                                    {"entropy", l.entropy},
                                                    {"mutual_information", l.mutual_information},
                                                    {"delta", l.delta},
                                                    {"oracle", l.oracle / solution_->stats.eps},
                                                    {"receiver_id", l.receiver},
                                                    {"source_id", l.source},
                                                    {"receiver_level", solution_->hierarchy.elements[l.receiver].level},
                                                    {"source_level", solution_->hierarchy.elements[l.source].level}};
    for (const auto& [name, value] : expected) {
      ASSERT_NE(cd->GetArray(name.c_str()), nullptr) << name;
      ASSERT_EQ(cd->GetArray(name.c_str())->GetComponent(c, 0), value) << name;
    }
    double from[3];
    grid->GetPoint(grid->GetCell(c)->GetPointId(0), from);
    const Vec3& centroid = solution_->hierarchy.elements[l.receiver].surface.centroid;
    ASSERT_EQ(from[0], centroid.x);
    ASSERT_EQ(from[2], centroid.z);
  }
  EXPECT_EQ(field_string(grid, "oracle"), "mi");
}

// The DataSet elements of a collection file (.pvd or .vtm), parsed as XML.
std::vector<std::map<std::string, std::string>> datasets(const fs::path& path) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  EXPECT_EQ(parser->Parse(), 1) << path;
  std::vector<std::map<std::string, std::string>> result;
  vtkXMLDataElement* root = parser->GetRootElement();
  if (!root || !root->GetNumberOfNestedElements()) return result;
  vtkXMLDataElement* collection = root->GetNestedElement(0);
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = collection->GetNestedElement(k);
    std::map<std::string, std::string> attributes;
    for (int a = 0; a < e->GetNumberOfAttributes(); ++a) attributes[e->GetAttributeName(a)] = e->GetAttributeValue(a);
    result.push_back(attributes);
  }
  return result;
}

// hmcr: one step per iteration, then the final solution, every leaf with its standard error.
TEST(OutputCommand, HmcrIterationsAsATimeSeries) {
  test::TempDir dir;
  auto r = test::run_hrad({"solve", "--method", "hmcr", "--oracle", "mi", "--eps", "0.5", "--rays", "40000",
                           "--write-passes", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = datasets(dir.path() / "passes.pvd");
  std::stringstream text;
  text << std::ifstream(dir.path() / "summary.txt").rdbuf();
  const std::string summary = text.str();
  const auto at = summary.find("iterations      ");
  ASSERT_NE(at, std::string::npos) << summary;
  const int iterations = std::stoi(summary.substr(at + 16));
  EXPECT_EQ(static_cast<int>(steps.size()), iterations + 1) << "one step per iteration and the final one";
  EXPECT_EQ(steps.back().at("name"), "final");
  auto leaves = read_vtu(dir.path() / "leaves.vtu");
  auto* stderr_array = leaves->GetCellData()->GetArray("radiosity_stderr");
  ASSERT_NE(stderr_array, nullptr);
  EXPECT_EQ(stderr_array->GetNumberOfComponents(), 3);
  double range[2];
  stderr_array->GetRange(range, 1);
  EXPECT_GT(range[1], 0);
  EXPECT_THAT(summary, HasSubstr("radiosity rays"));
}

TEST(OutputCommand, PassesAsATimeSeriesAndAllFilesWithMetadata) {
  test::TempDir dir;
  auto r = test::run_hrad(
      {"solve", "--oracle", "ks", "--eps", "0.05", "--links", "--write-passes", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = datasets(dir.path() / "passes.pvd");
  ASSERT_GE(steps.size(), 2u);
  int previous_leaves = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(std::stod(steps[k].at("timestep")), k + 1.0);
    auto grid = read_vtu(dir.path() / steps[k].at("file"));
    EXPECT_GE(grid->GetNumberOfCells(), previous_leaves);  // refinement only adds leaves
    previous_leaves = static_cast<int>(grid->GetNumberOfCells());
  }
  EXPECT_EQ(steps.back().at("name"), "final");
  EXPECT_EQ(read_vtu(dir.path() / "leaves.vtu")->GetNumberOfCells(), previous_leaves);

  std::vector<fs::path> files = {dir.path() / "leaves.vtu", dir.path() / "links.vtu"};
  for (const auto& block : datasets(dir.path() / "hierarchy.vtm")) files.push_back(dir.path() / block.at("file"));
  for (const fs::path& f : files) {
    auto grid = read_vtu(f);
    for (const char* key :
         {"oracle", "epsilon", "samples", "seed", "threads", "log_base", "rays", "leaves", "links", "refine_seconds",
          "solve_seconds", "scene", "scene_sha256", "hrad_version", "H_dv", "I_dv", "I_v", "delta"})
      EXPECT_NE(field_string(grid, key), "") << key << " in " << f;
    EXPECT_EQ(field_string(grid, "scene_sha256").size(), 64u);
    EXPECT_EQ(field_string(grid, "oracle"), "ks");
  }
}

TEST_F(Output, BundleNamesOneBlockPerSolution) {
  write_leaves_vtu(*scene_, *solution_, dir_.path() / "mi.vtu", options());
  write_leaves_vtu(*scene_, *solution_, dir_.path() / "ks.vtu", options());
  const fs::path path = dir_.path() / "compare.vtm";
  write_bundle_vtm(path, {{"mi", "mi.vtu"}, {"ks", "ks.vtu"}});
  vtkNew<vtkXMLMultiBlockDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto* blocks = vtkMultiBlockDataSet::SafeDownCast(reader->GetOutput());
  ASSERT_NE(blocks, nullptr);
  ASSERT_EQ(blocks->GetNumberOfBlocks(), 2u);
  EXPECT_STREQ(blocks->GetMetaData(0u)->Get(vtkCompositeDataSet::NAME()), "mi");
  EXPECT_STREQ(blocks->GetMetaData(1u)->Get(vtkCompositeDataSet::NAME()), "ks");
  EXPECT_EQ(blocks->GetBlock(1)->GetNumberOfElements(vtkDataObject::CELL), solution_->stats.leaves);
}

TEST_F(Output, DocumentationNamesEveryArrayWritten) {
  std::ifstream in(fs::path(HRAD_SOURCE_DIR) / "docs" / "output.md");
  ASSERT_TRUE(in) << "docs/output.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  // Documented arrays: the first column of the tables, `name`.
  std::set<std::string> documented;
  const std::regex row(R"(^\| `([a-z_A-Z0-9]+)` \|)");
  std::istringstream lines(text.str());
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) documented.insert(m[1]);
  }
  // Written arrays: cell, point and field data of every file kind.
  std::set<std::string> written;
  auto collect = [&](vtkUnstructuredGrid* g) {
    for (vtkFieldData* data : {static_cast<vtkFieldData*>(g->GetCellData()),
                               static_cast<vtkFieldData*>(g->GetPointData()), g->GetFieldData()})
      for (int k = 0; k < data->GetNumberOfArrays(); ++k) written.insert(data->GetAbstractArray(k)->GetName());
  };
  test::TempDir dir;
  auto r = test::run_hrad({"solve", "--oracle", "ks", "--eps", "0.05", "--links", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  collect(read_vtu(dir.path() / "leaves.vtu"));
  collect(read_vtu(dir.path() / "links.vtu"));
  collect(read_vtu(dir.path() / "hierarchy" / "level_0.vtu"));
  const fs::path clustered = dir.path() / "clustered";
  r = test::run_hrad({"solve", "--clustering", "--oracle", "ks", "--eps", "0.05", "--links", "-o", clustered.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  collect(read_vtu(clustered / "links.vtu"));
  collect(read_vtu(clustered / "hierarchy" / "clusters.vtu"));
  const fs::path hmcr = dir.path() / "hmcr";  // of an MGF scene, whose tessellation is recorded
  r = test::run_hrad({"solve", "office", "--method", "hmcr", "--oracle", "ks", "--eps", "0.05", "--rays", "20000",
                      "--links", "-o", hmcr.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  collect(read_vtu(hmcr / "leaves.vtu"));
  collect(read_vtu(hmcr / "links.vtu"));
  for (const std::string& name : written) EXPECT_TRUE(documented.count(name)) << name << " is not in docs/output.md";
  for (const std::string& name : documented) EXPECT_TRUE(written.count(name)) << name << " is documented, not written";
}

TEST(ParaView, OpensTheFilesAndFilters) {
  // Debian's python3-paraview, without which pvbatch cannot import paraview, conflicts with
  // libvtk9-dev: it is present only where the build's VTK was removed after building.
  if (std::system("command -v pvbatch > /dev/null 2>&1 && dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null |"
                  " grep -q 'install ok installed'") != 0)
    GTEST_SKIP() << "ParaView (pvbatch with python3-paraview) is not installed";
  test::TempDir dir;
  auto r = test::run_hrad({"solve", "--oracle", "mi", "--eps", "1e-3", "--links", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path script = fs::path(HRAD_SOURCE_DIR) / "tests" / "paraview_open.py";
  const std::string command = "xvfb-run -a pvbatch " + script.string() + " " + dir.path().string() + " > " +
                              (dir.path() / "pvbatch.log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(dir.path() / "pvbatch.log");
  std::stringstream text;
  text << log.rdbuf();
  ASSERT_EQ(status, 0) << text.str();
  EXPECT_THAT(text.str(), HasSubstr("hrad-paraview-ok"));
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

// Two unit squares side by side under a light; returns the point radiosity (G) at the shared
// corner (1, 0, 0) on each square, and each square's cell radiosity.
struct SeamValues {
  double point[2], cell[2];
};
SeamValues seam(bool same_material) {
  const Rgb grey{0.5, 0.5, 0.5}, other{0.6, 0.6, 0.6};
  Scene scene = test::make_scene({{test::rectangle(2, 0, 0, 1, 0, 1), grey, {}},
                                  {test::rectangle(2, 0, 1, 2, 0, 1), same_material ? grey : other, {}},
                                  {test::rectangle(2, 1, 0.2, 1.2, 0, 1, true), {}, {1, 1, 1}}},
                                 true);
  if (same_material) scene.patches[1].material = scene.patches[0].material;
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "none";
  Solution s = solve(scene, caster, o);
  auto grid = leaves_grid(scene, s);
  SeamValues v{};
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    const int patch = static_cast<int>(grid->GetCellData()->GetArray("patch_id")->GetComponent(c, 0));
    if (patch > 1) continue;
    v.cell[patch] = grid->GetCellData()->GetArray("radiosity")->GetComponent(c, 1);
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    for (vtkIdType k = 0; k < n; ++k) {
      double x[3];
      grid->GetPoint(ids[k], x);
      if (x[0] == 1 && x[1] == 0) v.point[patch] = grid->GetPointData()->GetArray("radiosity")->GetComponent(ids[k], 1);
    }
  }
  return v;
}

// A two-sided light 1 mm under the ceiling of a closed unit room lights the ceiling above it
// tens of times as bright as the rest. Its outline is a contact: the points of the ceiling
// around it take none of that piece's light (they took the mean of both sides: the 1 cm gap of
// ../shared's cube.mgf read 198% in Gouraud against 13% flat).
TEST(OutputShading, PointRadiosityDoesNotJoinAPieceUnderAnotherFace) {
  SceneInput input;
  input.name = "two-sided light";
  input.materials = {{"grey", {0.5, 0.5, 0.5}, {}, ""}, {"light", {}, {10, 10, 10}, ""}};
  for (const Polygon& wall : test::cube_faces(1)) {
    const auto v = wall.vertices();
    input.faces.push_back({{v.begin(), v.end()}, 0, 0, "wall", false});
  }
  const Polygon light_shape = test::rectangle(1, 0.999, 0.4, 0.6, 0.4, 0.6, true);
  const auto light = light_shape.vertices();
  input.faces.push_back({{light.begin(), light.end()}, 1, 0, "light", true});
  const Scene scene = build_scene(input);
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = 400;
  const Solution s = solve(scene, caster, o);
  auto grid = leaves_grid(scene, s);
  auto* covered_by = grid->GetCellData()->GetArray("covered_by");
  auto* cell_b = grid->GetCellData()->GetArray("radiosity");
  auto* point_b = grid->GetPointData()->GetArray("radiosity");
  ASSERT_NE(covered_by, nullptr);
  double covered = 0, brightest_cell = 0, brightest_point = 0;  // on the ceiling, green
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    const Patch& p = scene.patches[static_cast<size_t>(grid->GetCellData()->GetArray("patch_id")->GetComponent(c, 0))];
    if (p.face != 6 && p.normal.y < -0.5) {  // the ceiling, facing down
      EXPECT_EQ(covered_by->GetComponent(c, 0), p.covered_by);
      if (p.covered_by == 6) {
        covered = std::max(covered, cell_b->GetComponent(c, 1));
        continue;
      }
      EXPECT_EQ(p.covered_by, -1);
      brightest_cell = std::max(brightest_cell, cell_b->GetComponent(c, 1));
      vtkIdType n;
      const vtkIdType* ids;
      grid->GetCellPoints(c, n, ids);
      for (vtkIdType k = 0; k < n; ++k) brightest_point = std::max(brightest_point, point_b->GetComponent(ids[k], 1));
    }
  }
  ASSERT_GT(covered, 10 * brightest_cell);           // the piece over the light is modelled, and bright
  EXPECT_LT(brightest_point, 1.5 * brightest_cell);  // 2.5 times when joined
}

TEST(OutputShading, PointRadiosityJoinsCoplanarPatchesOfOneMaterialOnly) {
  const SeamValues same = seam(true);
  ASSERT_NE(same.cell[0], same.cell[1]);
  const double mean = 0.5 * (same.cell[0] + same.cell[1]);  // equal areas
  EXPECT_DOUBLE_EQ(same.point[0], mean);
  EXPECT_DOUBLE_EQ(same.point[1], mean);
  const SeamValues different = seam(false);
  EXPECT_DOUBLE_EQ(different.point[0], different.cell[0]);
  EXPECT_DOUBLE_EQ(different.point[1], different.cell[1]);
}

}  // namespace
}  // namespace hrad
