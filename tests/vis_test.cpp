// Offscreen figures, rendered headless (hrad starts its own Xvfb when there is no display) and
// checked as images: size, where the light is, that heat maps tell oracles apart, stored
// baselines, determinism, and clear failures.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/support.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;

vtkSmartPointer<vtkImageData> read_png(const fs::path& path) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

// Pixels of an RGB image within 8 of a colour in every channel.
int pixels_near(vtkImageData* image, std::array<int, 3> colour) {
  int dims[3], count = 0;
  image->GetDimensions(dims);
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      bool near = true;
      for (int c = 0; c < 3; ++c) near &= std::abs(image->GetScalarComponentAsDouble(x, y, 0, c) - colour[c]) <= 8;
      count += near;
    }
  return count;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Two small Cornell box solutions, by a classic oracle and an information-theory one.
class Figures : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    for (const char* oracle : {"ks", "mi"}) {
      auto r = test::run_hrad({"solve", "--oracle", oracle, "--target-elements", "400", "--threads", "2", "-o",
                               (dir_->path() / oracle).string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path leaves(const char* oracle) { return dir_->path() / oracle / "leaves.vtu"; }
  static fs::path render(const char* oracle, std::vector<std::string> options, const std::string& name) {
    const fs::path out = dir_->path() / name;
    std::vector<std::string> args = {"render", leaves(oracle).string(), "-o", out.string()};
    args.insert(args.end(), options.begin(), options.end());
    auto r = test::run_hrad(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }
  static test::TempDir* dir_;
};
test::TempDir* Figures::dir_ = nullptr;

TEST_F(Figures, SizeIsAsAskedAndTheLightIsTheBrightestRegion) {
  auto image = read_png(render("mi", {"--size", "240x160"}, "shaded.png"));
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(dims[0], 240);
  ASSERT_EQ(dims[1], 160);
  // The light, seen from the box's camera, projects to the top centre: rows 8-22% from the top,
  // columns 35-65% for a square view, narrower here (the horizontal field is wider).
  int white = 0;
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      if (p[0] < 250 || p[1] < 250 || p[2] < 250) continue;
      ++white;
      const double from_top = 1 - (y + 0.5) / dims[1], across = (x + 0.5) / dims[0];
      ASSERT_GT(from_top, 0.05) << x << "," << y;
      ASSERT_LT(from_top, 0.25) << x << "," << y;
      ASSERT_GT(across, 0.35) << x << "," << y;
      ASSERT_LT(across, 0.65) << x << "," << y;
    }
  EXPECT_GT(white, 20);
}

TEST_F(Figures, LevelHeatMapsDifferBetweenOracles) {
  auto ks = read_png(render("ks", {"--field", "level", "--range", "0,8", "--size", "200x200"}, "ks_level.png"));
  auto mi = read_png(render("mi", {"--field", "level", "--range", "0,8", "--size", "200x200"}, "mi_level.png"));
  int differ = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      auto* a = static_cast<unsigned char*>(ks->GetScalarPointer(x, y, 0));
      auto* b = static_cast<unsigned char*>(mi->GetScalarPointer(x, y, 0));
      differ += a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
    }
  EXPECT_GT(differ, 200 * 200 / 20);
}

TEST_F(Figures, RenderingIsDeterministic) {
  const auto first = bytes_of(render("mi", {"--edges", "--size", "160x160"}, "once.png"));
  const auto second = bytes_of(render("mi", {"--edges", "--size", "160x160"}, "twice.png"));
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, second);
}

// Against images stored in tests/baselines (regenerate: HRAD_UPDATE_BASELINES=1), with VTK's
// image comparison: a pixel's shift by one tolerated, colour differences below 16 of 255 ignored.
// Measured: identical images 0, Gouraud against flat shading with edges 149.
TEST_F(Figures, MatchStoredBaselines) {
  const bool update = std::getenv("HRAD_UPDATE_BASELINES") != nullptr;
  const std::vector<std::pair<std::string, std::vector<std::string>>> figures = {
      {"shaded", {}}, {"flat_edges", {"--flat", "--edges"}}, {"level", {"--field", "level", "--range", "0,8"}}};
  for (const auto& [name, options] : figures) {
    std::vector<std::string> args = options;
    args.insert(args.end(), {"--size", "200x200", "--exposure", "0.1"});
    const fs::path image = render("mi", args, name + ".png");
    const fs::path baseline = fs::path(HRAD_SOURCE_DIR) / "tests" / "baselines" / (name + ".png");
    if (update) fs::copy_file(image, baseline, fs::copy_options::overwrite_existing);
    ASSERT_TRUE(fs::exists(baseline)) << baseline;
    vtkNew<vtkImageDifference> difference;
    difference->AllowShiftOn();
    difference->AveragingOff();
    difference->SetThreshold(16);
    difference->SetInputData(read_png(image));
    difference->SetImageData(read_png(baseline));
    difference->Update();
    EXPECT_LT(difference->GetThresholdedError(), 1.0) << name;
  }
}

// hrad error's points drawn over the solution, in the diverging map: the Cornell box has no
// blue of its own, so blue pixels are points where the solution reads below the reference.
TEST_F(Figures, ThePointsOfAnErrorShowWhereItSits) {
  const fs::path reference = dir_->path() / "points_reference.vtp", points = dir_->path() / "points.vtp";
  ASSERT_EQ(test::run_hrad({"reference", "--points", "400", "--paths", "8", "-o", reference.string()}).exit_code, 0);
  auto r = test::run_hrad({"error", leaves("mi").string(), reference.string(), "-o", points.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto bluish = [](vtkImageData* image) {
    int dims[3], count = 0;
    image->GetDimensions(dims);
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const double red = image->GetScalarComponentAsDouble(x, y, 0, 0),
                     blue = image->GetScalarComponentAsDouble(x, y, 0, 2);
        count += blue > red + 60;
      }
    return count;
  };
  const auto plain = read_png(render("mi", {"--size", "300x300"}, "plain.png"));
  const auto marked = read_png(
      render("mi", {"--size", "300x300", "--points", points.string(), "--point-range", "0.05"}, "marked.png"));
  EXPECT_EQ(bluish(plain), 0);
  EXPECT_GT(bluish(marked), 50);
  // An array the points lack is named, before any rendering.
  r = test::run_hrad({"render", leaves("mi").string(), "--points", points.string(), "--point-field", "error_nothing",
                      "-o", (dir_->path() / "none.png").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(points.string() + ": not the points of hrad error -o"));
  EXPECT_FALSE(fs::exists(dir_->path() / "none.png"));
}

TEST_F(Figures, AFieldThatDoesNotExistFailsClearly) {
  const fs::path out = dir_->path() / "none.png";
  auto r = test::run_hrad({"render", leaves("mi").string(), "--field", "no_such_field", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no cell array 'no_such_field'"));
  EXPECT_THAT(r.err, HasSubstr("delta_density"));  // it says what there is
  EXPECT_FALSE(fs::exists(out));
}

// A scene without a camera is drawn from outside its bounds, where an interior is unlit: said on
// stderr, so that a black picture comes with its reason. The Cornell box's own camera is not.
TEST_F(Figures, AViewOfTheBoundsIsSaid) {
  test::TempDir scene;
  scene.write("room.mtl", "newmtl wall\nKd 0.5 0.5 0.5\nnewmtl lamp\nKd 0 0 0\nKe 1 1 1\n");
  const fs::path obj = scene.write("room.obj",
                                   "mtllib room.mtl\nusemtl wall\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"
                                   "usemtl lamp\nv 0 0 1\nv 0 1 1\nv 1 1 1\nv 1 0 1\nf 5 6 7 8\n");
  const fs::path solved = scene.path() / "solved";
  ASSERT_EQ(test::run_hrad({"solve", obj.string(), "--oracle", "tp", "--target-elements", "20", "-o", solved.string()})
                .exit_code,
            0);
  auto r = test::run_hrad({"render", solved.string(), "-o", (scene.path() / "room.png").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("has no camera: the view is of its bounds"));
  EXPECT_TRUE(fs::exists(scene.path() / "room.png"));
  auto given = test::run_hrad({"render", solved.string(), "--eye", "0.5", "0.5", "0.9", "--center", "0.5", "0.5", "0",
                               "-o", (scene.path() / "given.png").string()});
  EXPECT_EQ(given.exit_code, 0) << given.err;
  EXPECT_THAT(given.err, Not(HasSubstr("has no camera")));
  auto box = test::run_hrad({"render", leaves("mi").string(), "-o", (dir_->path() / "box.png").string()});
  EXPECT_EQ(box.exit_code, 0) << box.err;
  EXPECT_THAT(box.err, Not(HasSubstr("has no camera")));
}

TEST_F(Figures, NoDisplayAndNoXvfbIsAClearMessage) {
  // No DISPLAY and no Xvfb on the PATH: hrad must give up with a message, not crash or hang.
  const fs::path out = dir_->path() / "nodisplay.png";
  const std::string command = "env -u DISPLAY PATH=/nonexistent '" + std::string(HRAD_EXECUTABLE) + "' render '" +
                              leaves("mi").string() + "' -o '" + out.string() + "' 2> '" +
                              (dir_->path() / "nodisplay.err").string() + "'";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_THAT(bytes_of(dir_->path() / "nodisplay.err"), HasSubstr("Xvfb could not be started"));
  EXPECT_THAT(bytes_of(dir_->path() / "nodisplay.err"), HasSubstr("Debian package xvfb"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(Compare, GridsTablesAndBundle) {
  test::TempDir dir;
  auto r = test::run_hrad({"compare", "--oracles", "tp,ks,ti,is", "--target-elements", "200", "--panel", "120",
                           "--threads", "2", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"compare_shaded.png", "compare_mesh.png", "compare_level.png"}) {
    auto image = read_png(dir.path() / name);
    int dims[3];
    image->GetDimensions(dims);
    EXPECT_EQ(dims[0], 240) << name;  // two columns: classic | information theory
    EXPECT_EQ(dims[1], 240) << name;  // rows TP|TI, KS|IS
  }
  std::ifstream csv(dir.path() / "compare.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("oracle,seed,leaves,links,rays"));
  std::vector<std::string> order;
  while (std::getline(csv, line)) order.push_back(line.substr(0, line.find(',')));
  EXPECT_EQ(order, (std::vector<std::string>{"tp", "ti", "ks", "is"}));
  EXPECT_TRUE(fs::exists(dir.path() / "compare.md"));
  EXPECT_TRUE(fs::exists(dir.path() / "compare.vtm"));
  for (const char* oracle : {"tp", "ks", "ti", "is"})
    EXPECT_TRUE(fs::exists(dir.path() / (std::string(oracle) + ".vtu")));
}

// With a reference, the csv has each solve's error, the same as hrad error's on its .vtu, and
// with several seeds a row for each; the table their means and spread.
TEST(Compare, WithAReferenceTablesEachOraclesErrorPerSeed) {
  test::TempDir dir;
  const std::string reference = (dir.path() / "reference.vtp").string();
  ASSERT_EQ(test::run_hrad({"reference", "--points", "200", "--paths", "16", "-o", reference}).exit_code, 0);
  auto r = test::run_hrad({"compare", "--oracles", "tp,mi", "--target-elements", "200", "--panel", "64", "--threads",
                           "2", "--seeds", "2", "--reference", reference, "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(dir.path() / "compare.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "oracle,seed,leaves,links,rays,refine_seconds,solve_seconds,search_seconds,epsilon,flat_rms,gouraud_rms,"
            "linear_rms,linear_bias,resolution");
  std::vector<std::pair<std::string, std::string>> runs;
  std::map<std::string, std::vector<double>> linear;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 14u) << line;
    runs.emplace_back(cells[0], cells[1]);
    linear[cells[0]].push_back(std::stod(cells[11]));
    if (cells[1] != "1") continue;  // the first seed's solution is the one written
    auto error = test::run_hrad({"error", (dir.path() / (cells[0] + ".vtu")).string(), reference});
    ASSERT_EQ(error.exit_code, 0) << error.err;
    const size_t at = error.out.find("linear ");
    ASSERT_NE(at, std::string::npos);
    std::istringstream printed(error.out.substr(error.out.find("rms", at) + 3));
    double rms = -1;
    printed >> rms;
    EXPECT_NEAR(std::stod(cells[11]), rms, 5.1e-5) << cells[0];
  }
  EXPECT_EQ(runs,
            (std::vector<std::pair<std::string, std::string>>{{"tp", "1"}, {"tp", "2"}, {"mi", "1"}, {"mi", "2"}}));
  EXPECT_NE(linear["mi"][0], linear["mi"][1]);  // another seed, other lines
  EXPECT_THAT(r.out, HasSubstr("| flat RMS | Gouraud RMS | linear RMS | bias |"));
  EXPECT_THAT(r.out, HasSubstr("Means over seeds 1 to 2"));
  EXPECT_THAT(r.out, HasSubstr("Against " + reference));
  // The table's linear RMS of MI: the mean of its two solves, with their spread.
  const size_t row = r.out.find("| mi |");
  ASSERT_NE(row, std::string::npos);
  std::vector<std::string> cells;
  std::istringstream in(r.out.substr(row, r.out.find('\n', row) - row));
  for (std::string cell; std::getline(in, cell, '|');) cells.push_back(cell);
  ASSERT_GE(cells.size(), 12u);
  EXPECT_THAT(cells[11], HasSubstr(" ± "));
  EXPECT_NEAR(std::stod(cells[11]), 50 * (linear["mi"][0] + linear["mi"][1]), 0.0051);
}

TEST(Compare, ParaViewScriptDrawsTheBundle) {
  if (std::system("command -v pvbatch > /dev/null 2>&1 && dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null |"
                  " grep -q 'install ok installed'") != 0)
    GTEST_SKIP() << "ParaView (pvbatch with python3-paraview) is not installed";
  test::TempDir dir;
  auto r = test::run_hrad(
      {"compare", "--oracles", "ks,is", "--target-elements", "200", "--panel", "120", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path script = fs::path(HRAD_SOURCE_DIR) / "vis" / "paraview" / "compare_oracles.py";
  const fs::path png = dir.path() / "paraview.png";
  const std::string command = "xvfb-run -a pvbatch '" + script.string() + "' '" +
                              (dir.path() / "compare.vtm").string() + "' '" + png.string() + "' > '" +
                              (dir.path() / "log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << bytes_of(dir.path() / "log");
  auto image = read_png(png);
  double range[2];
  image->GetScalarRange(range);
  EXPECT_GT(range[1], range[0]) << "blank image";
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

// `--office` adds clustering's target on an MGF scene (RenderPark's office in the README; the
// shared cube room here, which solves in seconds): link HR's time against 30 s and its memory
// budget, and its error next to hmcr's, both rows with figures.
TEST(Bench, MeasuresClusteringOnAnOffice) {
  const std::filesystem::path cube = std::filesystem::path(HRAD_SHARED_DIR) / "scenes" / "mgf" / "cube.mgf";
  if (!std::filesystem::exists(cube)) GTEST_SKIP() << cube << " is not here";
  test::TempDir dir;
  auto r = test::run_hrad({"bench", "--oracles", "tp", "--methods", "hr", "--elements", "150", "--reference-points",
                           "500", "--reference-paths", "64", "--threads", "2", "--office", cube.string(), "-o",
                           dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // One budget makes one-point series: drawn as markers, not as lines VTK refuses to draw, and
  // seen (the first two series' colours), also where the leaves span less than a factor of 2.
  EXPECT_THAT(r.err, testing::Not(HasSubstr("ERR|")));
  for (const char* plot : {"error_vs_time.png", "error_vs_leaves.png"}) {
    auto image = read_png(dir.path() / plot);
    EXPECT_GT(pixels_near(image, {0, 114, 178}), 10) << plot;
    EXPECT_GT(pixels_near(image, {213, 94, 0}), 10) << plot;
  }
  const std::string md = bytes_of(dir.path() / "bench.md");
  ASSERT_THAT(md, HasSubstr("## RenderPark's office"));
  EXPECT_THAT(md, testing::ContainsRegex("link HR with clustering, tp at 19000 leaves, .* links in [0-9.]+ s "
                                         "\\(target under 30 s\\): (met|not met); its peak [0-9.]+ MiB"));
  EXPECT_THAT(md,
              testing::ContainsRegex("\\| link HR, clustering, tp \\| [0-9]+ \\| [0-9.]+ \\| [0-9.]+% \\| [0-9.]+% \\| "
                                     "[0-9.]+% \\|"));
  EXPECT_THAT(md, testing::ContainsRegex("\\| hmcr, tp, 268500 rays \\| [0-9]+ \\| [0-9.]+ \\| [0-9.]+% \\|"));
  // A missing office fails at once, before the bench's runs, naming the file.
  auto missing =
      test::run_hrad({"bench", "--office", (dir.path() / "nowhere.mgf").string(), "-o", (dir.path() / "out").string()});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.err, HasSubstr("nowhere.mgf: cannot be read"));
}

TEST(Bench, WritesTablesAndPlots) {
  test::TempDir dir;
  auto r = test::run_hrad({"bench", "--oracles", "ks,is", "--elements", "150,3000", "--rays-per-leaf", "100",
                           "--reference-points", "1000", "--reference-paths", "64", "--threads", "2", "-o",
                           dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(dir.path() / "bench.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("rays_per_second,raw_rays_per_second,rms_flat,rms_gouraud"));
  int rows = 0;
  std::map<std::string, std::vector<double>> gouraud;  // per method and oracle, in budget order
  while (std::getline(csv, line)) {
    ++rows;
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
    gouraud[fields[0] + " " + fields[1]].push_back(std::stod(fields[fields.size() - 2]));
  }
  EXPECT_EQ(rows, 12);  // two methods, two oracles and the uniform baseline, at two budgets
  for (const auto& [oracle, errors] : gouraud) {
    ASSERT_EQ(errors.size(), 2u) << oracle;
    EXPECT_LT(errors[1], errors[0]) << oracle << ": more leaves, less error";
  }
  EXPECT_THAT(bytes_of(dir.path() / "bench.json"), HasSubstr("\"raw_rays_per_second\""));
  // Every target with its measured value, met or not: one line per oracle and baseline for the
  // ray rate and the memory, the bench's duration, and the three orientation errors.
  const std::string md = bytes_of(dir.path() / "bench.md");
  EXPECT_THAT(md, HasSubstr("## Targets"));
  EXPECT_THAT(md, HasSubstr("- ks: "));
  EXPECT_THAT(md, HasSubstr("- uniform at "));
  EXPECT_THAT(md, HasSubstr("The whole bench in under 10 minutes: "));
  // The row corrections' share, link HR's oracles only (the uniform baseline has no rows to
  // correct), each budget once.
  const std::string shares_title = "Link HR's row corrections at most a quarter of refine + solve";
  ASSERT_THAT(md, HasSubstr(shares_title));
  const std::string shares =
      md.substr(md.find(shares_title), md.find("\n\n", md.find(shares_title)) - md.find(shares_title));
  EXPECT_THAT(shares, testing::ContainsRegex("- ks: [0-9]+% at [0-9]+ leaves, met at [01] of 1"));
  EXPECT_THAT(shares, testing::ContainsRegex("- is: [0-9]+% at [0-9]+ leaves, met at [01] of 1"));
  EXPECT_THAT(shares, testing::Not(HasSubstr("uniform")));
  EXPECT_THAT(shares, testing::Not(HasSubstr("hmcr")));
  EXPECT_THAT(md, HasSubstr("- 1.1% in 19.00 s: "));
  EXPECT_THAT(md, HasSubstr("- ks (hmcr): "));
  EXPECT_THAT(md, HasSubstr("## hmcr"));
  EXPECT_THAT(md, HasSubstr("- 3.9% in 3.1 s (target 0.31 s): "));
  EXPECT_THAT(md, HasSubstr("The scene with every quad cut 16 x 16 ("));
  // The per-face table at the largest budget: every face of the box with a point, a column per run.
  EXPECT_THAT(md, HasSubstr("## Per face, at 3000 leaves"));
  EXPECT_THAT(md, HasSubstr("| 0 floor ("));
  EXPECT_THAT(md, HasSubstr("| face | ks | is | uniform | ks (hmcr) | is (hmcr) | uniform (hmcr) |"));
  EXPECT_THAT(md, HasSubstr("| is (hmcr) | uniform (hmcr) | resolved to |"));
  EXPECT_THAT(md, HasSubstr("The largest bias of an oracle on a face: "));
  EXPECT_THAT(md, HasSubstr("The uniform baseline's largest: "));
  EXPECT_THAT(md, HasSubstr("Link HR's accuracy (linear reconstruction):"));
  EXPECT_THAT(md, HasSubstr("- 1.4% within 3.0 s: "));
  for (const char* plot : {"error_vs_time.png", "error_vs_leaves.png"}) {
    auto image = read_png(dir.path() / plot);
    double range[2];
    image->GetScalarRange(range);
    EXPECT_GT(range[1], range[0]) << plot << " is blank";
  }
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

TEST(Compare, TheOfficeInItsNamedViews) {
  test::TempDir dir;
  auto r = test::run_hrad({"compare", "office", "--method", "hmcr", "--rays", "60000", "--oracles", "tp,ti",
                           "--target-elements", "2000", "--view", "chair", "--panel", "96", "--threads", "2", "-o",
                           dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"compare_shaded_chair.png", "compare_mesh_chair.png", "compare_level_chair.png"})
    EXPECT_TRUE(fs::exists(dir.path() / name)) << name;
  EXPECT_FALSE(fs::exists(dir.path() / "compare_shaded_overview.png"));  // only the view asked for
  EXPECT_FALSE(fs::exists(dir.path() / "compare_shaded.png"));
  // The panels are not black: the office is lit and seen from inside, its walls facing the view.
  auto image = read_png(dir.path() / "compare_shaded_chair.png");
  double sum = 0;
  int dims[3];
  image->GetDimensions(dims);
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0] / 2; ++x) sum += image->GetScalarComponentAsDouble(x, y, 0, 1);
  EXPECT_GT(sum / (dims[0] / 2 * dims[1]), 40);
}

}  // namespace
}  // namespace hrad
