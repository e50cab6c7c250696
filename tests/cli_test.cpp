// The hrad executable: its output on the Cornell box, and a clear message with a non-zero exit
// for every kind of bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "io/reference_io.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::run_hrad;
using testing::HasSubstr;

const std::string cornell = std::string(HRAD_SOURCE_DIR) + "/data/cornell_box.obj";

TEST(Cli, InfoOnTheCornellBox) {
  auto r = run_hrad({"info", cornell});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("faces           16\n"));
  // 17 patches, of which the floor and the ceiling are cut where the blocks and the light touch
  // them, into 18 pieces; the 5 under the blocks and above the light are left out.
  EXPECT_THAT(r.out, HasSubstr("patches         28 "));
  EXPECT_THAT(r.out, HasSubstr("contacts        2 patches cut into 18 pieces"));
  EXPECT_THAT(r.out, HasSubstr("5 pieces no light reaches"));
  EXPECT_THAT(r.out, HasSubstr("emitters        1\n"));
  // pi * (17, 12, 4) * 130 * 105
  EXPECT_THAT(r.out, HasSubstr("emitted power   729006.575 514592.877 171530.959\n"));
  EXPECT_THAT(r.out, HasSubstr("dropped faces   0"));
}

TEST(Cli, InfoWritesThePatchesAndThoseContactsLeftOut) {
  test::TempDir dir;
  auto r = run_hrad({"info", "-o", (dir.path() / "patches.vtu").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("patches_left_out.vtu (the 5 pieces left out)"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "patches.vtu"));
  std::ifstream left_out(dir.path() / "patches_left_out.vtu");
  std::stringstream text;
  text << left_out.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("NumberOfCells=\"5\""));
  // Without contacts nothing is left out, and no second file is written.
  test::TempDir whole;
  r = run_hrad({"info", "--no-contacts", "-o", (whole.path() / "patches.vtu").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(whole.path() / "patches_left_out.vtu"));
}

TEST(Cli, EmbeddedSceneIsTheDefault) {
  auto r = run_hrad({"info", "--no-contacts"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("patches         17 "));
  EXPECT_THAT(r.out, HasSubstr("contacts        not looked for"));
}

TEST(Cli, VersionAndHelp) {
  auto v = run_hrad({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_THAT(v.out, HasSubstr("hrad " HRAD_VERSION));
  auto h = run_hrad({"info", "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_THAT(h.out, HasSubstr("--vtu"));
  EXPECT_NE(run_hrad({}).exit_code, 0);  // a subcommand is required
  EXPECT_NE(run_hrad({"frobnicate"}).exit_code, 0);
}

TEST(Cli, WritesThePatchesAsVtu) {
  test::TempDir dir;
  auto out = dir.path() / "sub" / "patches.vtu";
  auto r = run_hrad({"info", cornell, "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(out));
}

TEST(Cli, UnwritableOutputFailsBeforeReadingAndLeavesNothing) {
  test::TempDir dir;
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::geteuid() == 0) {
    // root writes anywhere: make the output's parent a file instead.
    std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_all);
    dir.write("blocker", "");
    auto r = run_hrad({"info", cornell, "-o", (dir.path() / "blocker" / "p.vtu").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.err, HasSubstr("blocker"));
    return;
  }
  auto r = run_hrad({"info", cornell, "-o", (dir.path() / "p.vtu").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("not writable"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "p.vtu"));
}

struct BadInput {
  const char* name;
  const char* obj;
  const char* mtl;
  const char* expected;  // the message after "hrad: error: <dir>/"
  friend void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }
};

class CliBadInput : public testing::TestWithParam<BadInput> {};

constexpr const char* lamp_mtl = "newmtl lamp\nKd 0.5 0.5 0.5\nKe 1 1 1\n";
constexpr const char* triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST_P(CliBadInput, NamesFileAndLineAndExitsNonZero) {
  const BadInput& bad = GetParam();
  test::TempDir dir;
  dir.write("scene.mtl", bad.mtl);
  auto obj = dir.write("scene.obj", bad.obj);
  auto r = run_hrad({"info", obj.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("hrad: error: " + dir.path().string() + "/" + bad.expected));
}

INSTANTIATE_TEST_SUITE_P(
    Obj, CliBadInput,
    testing::Values(
        BadInput{"malformed_vertex", "mtllib scene.mtl\nusemtl lamp\nv 0 0\n", lamp_mtl,
                 "scene.obj:3: a vertex needs 3 coordinates"},
        BadInput{"not_a_number", "v 0 zero 0\n", lamp_mtl, "scene.obj:1: 'zero' is not a number"},
        BadInput{"malformed_face", "mtllib scene.mtl\nusemtl lamp\nv 0 0 0\nf 1 2\n", lamp_mtl,
                 "scene.obj:4: a face needs at least 3 vertices"},
        BadInput{"bad_face_token", "v 0 0 0\nf 1 a 3\n", lamp_mtl, "scene.obj:2: 'a' is not a vertex reference"},
        BadInput{"unknown_statement", "v 0 0 0\nvx 1 2\n", lamp_mtl, "scene.obj:2: unknown statement 'vx'"},
        BadInput{"index_out_of_range", "mtllib scene.mtl\nusemtl lamp\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", lamp_mtl,
                 "scene.obj:6: vertex index 4 is out of range"},
        BadInput{"nan_coordinate", "v 0 0 0\nv nan 0 0\n", lamp_mtl,
                 "scene.obj:2: vertex has a NaN or infinite coordinate"},
        BadInput{"inf_coordinate", "v 0 0 0\nv 1 0 0\nv 0 inf 0\n", lamp_mtl,
                 "scene.obj:3: vertex has a NaN or infinite coordinate"},
        BadInput{"kd_one", "mtllib scene.mtl\n", "newmtl lamp\nKe 1 1 1\nKd 0.5 1.0 0.5\n",
                 "scene.mtl:3: material 'lamp': Kd components must be in [0, 1)"},
        BadInput{"kd_negative", "mtllib scene.mtl\n", "# materials\nnewmtl lamp\nKd -0.1 0.5 0.5\n",
                 "scene.mtl:3: material 'lamp': Kd components must be in [0, 1)"},
        BadInput{"undefined_material", "usemtl nothing\n", lamp_mtl, "scene.obj:1: material 'nothing' is not defined"},
        BadInput{"missing_mtl", "mtllib other.mtl\n", lamp_mtl,
                 "scene.obj:1: cannot open material library 'other.mtl'"},
        BadInput{"no_emitter", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", lamp_mtl, "scene.obj: scene has no emitter"},
        BadInput{"no_faces", triangle, lamp_mtl, "scene.obj: no faces"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, MissingFile) {
  auto r = run_hrad({"info", "/nonexistent/scene.obj"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("hrad: error: /nonexistent/scene.obj: no such file"));
}

TEST(Cli, UnknownFormat) {
  test::TempDir dir;
  auto f = dir.write("scene.xyz", "");
  auto r = run_hrad({"info", f.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("unknown scene format '.xyz'"));
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

using testing::HasSubstr;

TEST(CliSolve, TargetElementsOnTheCornellBox) {
  test::TempDir dir;
  auto r = test::run_hrad(
      {"solve", "--oracle", "mi", "--target-elements", "300", "--threads", "2", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream summary(r.out);
  int leaves = 0;
  for (std::string line; std::getline(summary, line);)
    if (line.rfind("leaves", 0) == 0) leaves = std::stoi(line.substr(6));
  EXPECT_NEAR(leaves, 300, 9);
  for (const char* field : {"links", "rays", "refine time", "solve time", "passes", "emitted power", "absorbed power",
                            "escaped power", "H_dv", "I_dv", "I_v", "delta"})
    EXPECT_THAT(r.out, HasSubstr(field));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "leaves.vtu"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "summary.txt"));
  EXPECT_EQ(r.err, "");  // no progress display when not a terminal
}

TEST(CliSolve, EpsilonAndTargetExcludeEachOther) {
  test::TempDir dir;
  auto r = test::run_hrad({"solve", "--eps", "1e-3", "--target-elements", "100", "-o", dir.path().string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("excludes"));
}

TEST(CliSolve, AnOracleNeedsAThreshold) {
  test::TempDir dir;
  auto r = test::run_hrad({"solve", "--oracle", "ks", "-o", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("--eps"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "leaves.vtu"));
}

// A number out of its range gets the rule it breaks, not CLI11's bounds printed as doubles
// ("not in range 0.000000 to 1797693134862315708..."); NaN is no number, though no comparison
// with a bound rejects it.
TEST(Cli, NumbersOutOfRangeStateTheRule) {
  test::TempDir dir;
  const std::string out = dir.path().string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"reference", "--paths", "0", "-o", out + "/r.vtp"}, "--paths: 0 is not positive: give more than 0"},
      {{"solve", "--target-elements", "-5", "-o", out}, "--target-elements: -5 is not positive"},
      {{"solve", "--oracle", "tp", "--eps", "nan", "-o", out}, "--eps: nan is not a number"},
      {{"solve", "--threads", "-1", "--target-elements", "10", "-o", out}, "--threads: -1 is negative: give 0 or more"},
  };
  for (const auto& [arguments, message] : cases) {
    auto r = test::run_hrad(arguments);
    EXPECT_NE(r.exit_code, 0) << message;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_THAT(r.err, Not(HasSubstr("17976931348623157")));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(CliSolve, UnknownOracle) {
  auto r = test::run_hrad({"solve", "--oracle", "xyz", "--eps", "1"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("xyz"));
}

// hrad error takes a solve's output folder for its leaves, and files that are not VTK XML get
// hrad's own message alone, without VTK's parser printing its errors first.
TEST(CliError, TakesASolvesFolderAndRefusesOtherFilesQuietly) {
  test::TempDir dir;
  const std::string solution = (dir.path() / "tp").string(), reference = (dir.path() / "reference.vtp").string();
  ASSERT_EQ(test::run_hrad({"solve", "--oracle", "tp", "--target-elements", "200", "-o", solution}).exit_code, 0);
  ASSERT_EQ(test::run_hrad({"reference", "--points", "100", "--paths", "8", "-o", reference}).exit_code, 0);
  auto r = test::run_hrad({"error", solution, reference});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("linear"));
  const std::string text = dir.write("notes.vtu", "not XML\n").string();
  for (const auto& [arguments, message] :
       {std::pair{std::vector<std::string>{"error", text, reference}, text + ": not a leaves .vtu"},
        std::pair{std::vector<std::string>{"error", solution, text}, text + ": not an hrad reference"},
        std::pair{std::vector<std::string>{"render", text, "-o", (dir.path() / "x.png").string()},
                  text + ": not a VTK unstructured grid"}}) {
    r = test::run_hrad(arguments);
    EXPECT_EQ(r.exit_code, 1) << arguments[0];
    EXPECT_THAT(r.err, HasSubstr("hrad: error: " + message));
    EXPECT_THAT(r.err, testing::Not(HasSubstr("vtkXML"))) << arguments[0];
  }
}

namespace fs = std::filesystem;

// The rms of one of hrad error's lines ("linear                 rms   0.0723  bias ...") or of a
// summary's ("error linear    rms 0.0723  bias ..."), as printed.
std::string printed_rms(const std::string& out, const std::string& line_start) {
  const size_t line = out.find(line_start);
  if (line == std::string::npos) return "";
  std::istringstream in(out.substr(out.find("rms", line) + 3));
  std::string rms;
  in >> rms;
  return rms;
}

// With --reference, a solve's summary ends with its error against it: the same figures as hrad
// error's on the leaves it wrote.
TEST(CliSolve, ReportsItsErrorAgainstAReference) {
  test::TempDir dir;
  const std::string solution = (dir.path() / "tp").string(), reference = (dir.path() / "reference.vtp").string();
  ASSERT_EQ(test::run_hrad({"reference", "--points", "200", "--paths", "16", "-o", reference}).exit_code, 0);
  auto r = test::run_hrad({"solve", "--oracle", "tp", "--target-elements", "300", "--threads", "2", "--reference",
                           reference, "-o", solution});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("reference       " + reference + " ("));
  auto error = test::run_hrad({"error", solution, reference});
  ASSERT_EQ(error.exit_code, 0) << error.err;
  for (const std::string kind : {"flat", "gouraud", "linear"}) {
    const std::string from_solve = printed_rms(r.out, "error " + kind);
    EXPECT_FALSE(from_solve.empty()) << kind;
    EXPECT_EQ(from_solve, printed_rms(error.out, kind + "  ")) << kind;
  }
  std::ifstream summary(dir.path() / "tp" / "summary.txt");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("error linear    rms " + printed_rms(r.out, "error linear")));
}

// A reference says nothing of a solution of another scene, nor of the same MGF scene made of
// other polygons: its points would lie in the wrong faces or in none, and its error read 0, as
// if exact. It is refused, naming it; by solve and compare before any solving.
TEST(CliError, RefusesAReferenceOfAnotherSceneOrTessellation) {
  test::TempDir dir;
  const std::string solution = (dir.path() / "tp").string(), office = (dir.path() / "office.vtp").string(),
                    coarse = (dir.path() / "coarse.vtp").string();
  ASSERT_EQ(test::run_hrad({"solve", "--oracle", "tp", "--target-elements", "200", "-o", solution}).exit_code, 0);
  ASSERT_EQ(test::run_hrad({"reference", "office", "--points", "20", "--paths", "2", "-o", office}).exit_code, 0);
  ASSERT_EQ(
      test::run_hrad({"reference", "office", "--curve-divisions", "2", "--points", "20", "--paths", "2", "-o", coarse})
          .exit_code,
      0);
  auto r = test::run_hrad({"error", solution, office});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("hrad: error: " + office +
                               ": a reference of office, but the solution is of cornell_box, another scene file"));
  EXPECT_EQ(r.out, "");
  // At once: a hundred million leaves would take hours.
  const fs::path later = dir.path() / "later";
  for (const std::vector<std::string>& arguments :
       {std::vector<std::string>{"solve", "--oracle", "mi", "--target-elements", "100000000"},
        std::vector<std::string>{"compare", "--oracles", "tp", "--target-elements", "100000000"}}) {
    std::vector<std::string> with = arguments;
    with.insert(with.end(), {"--reference", office, "-o", later.string()});
    r = test::run_hrad(with);
    EXPECT_EQ(r.exit_code, 1) << arguments[0];
    EXPECT_THAT(r.err, HasSubstr(office + ": a reference of office, but the solution is of cornell_box"));
  }
  r = test::run_hrad({"solve", "office", "--method", "hmcr", "--oracle", "tp", "--target-elements", "100000000",
                      "--reference", coarse, "-o", later.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(coarse + ": traced with --curve-divisions 2, but the solution is made with 4"));
  EXPECT_TRUE(!fs::exists(later) || fs::is_empty(later));
}

// hrad error -o writes the reference's points with what the solution puts there: the rms of
// their errors, the reference's noise removed, is the rms it prints.
TEST(CliError, WritesWhereTheErrorSits) {
  test::TempDir dir;
  const std::string solution = (dir.path() / "tp").string(), reference = (dir.path() / "reference.vtp").string();
  const std::string points = (dir.path() / "errors" / "points.vtp").string();
  ASSERT_EQ(test::run_hrad({"solve", "--oracle", "tp", "--target-elements", "300", "-o", solution}).exit_code, 0);
  ASSERT_EQ(test::run_hrad({"reference", "--points", "300", "--paths", "16", "-o", reference}).exit_code, 0);
  auto r = test::run_hrad({"error", solution, reference, "-o", points});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(points.c_str());
  reader->Update();
  vtkPolyData* read = reader->GetOutput();
  ASSERT_EQ(read->GetNumberOfPoints(), 300);
  vtkPointData* data = read->GetPointData();
  for (const char* name : {"reference", "reference_stderr", "flat", "gouraud", "linear", "error_flat", "error_gouraud",
                           "error_linear", "kind", "face_id"})
    ASSERT_NE(data->GetArray(name), nullptr) << name;
  std::map<std::string, double> largest_share;  // of a face's squares in the whole, from the file
  for (const std::string kind : {"flat", "gouraud", "linear"}) {
    vtkDataArray *error = data->GetArray(("error_" + kind).c_str()), *reference_y = data->GetArray("reference"),
                 *noise = data->GetArray("reference_stderr"), *what = data->GetArray("kind"),
                 *face = data->GetArray("face_id");
    double squares = 0, noise_squares = 0, mean = 0;
    std::map<int, double> squares_by_face;
    int reflecting = 0;
    for (vtkIdType k = 0; k < read->GetNumberOfPoints(); ++k) {
      if (what->GetComponent(k, 0) != 0) continue;
      ++reflecting;
      squares += std::pow(error->GetComponent(k, 0), 2);
      squares_by_face[static_cast<int>(face->GetComponent(k, 0))] += std::pow(error->GetComponent(k, 0), 2);
      noise_squares += std::pow(noise->GetComponent(k, 0), 2);
      mean += reference_y->GetComponent(k, 0);
    }
    ASSERT_GT(reflecting, 250);
    mean /= reflecting;
    const double rms = std::sqrt(std::max(0.0, squares / reflecting - noise_squares / reflecting / (mean * mean)));
    EXPECT_NEAR(rms, std::stod(printed_rms(r.out, kind + "  ")), 5.1e-5) << kind;
    for (const auto& [f, face_squares] : squares_by_face)
      largest_share[kind] = std::max(largest_share[kind], 100 * face_squares / squares);
  }
  EXPECT_THAT(r.out, HasSubstr("wrote           " + points));
  // The faces holding most of each reconstruction's squared error: at most five, their shares
  // in decreasing order and within the whole.
  const size_t faces = r.out.find("the faces that hold most of the squared error:\n");
  ASSERT_NE(faces, std::string::npos);
  std::istringstream lines(r.out.substr(faces));
  std::string line;
  std::getline(lines, line);
  for (const char* kind : {"flat", "gouraud", "linear"}) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line.rfind(kind, 0), 0u) << line;
    std::vector<double> shares;
    for (size_t at = line.find("points) "); at != std::string::npos; at = line.find("points) ", at + 1))
      shares.push_back(std::stod(line.substr(at + 8)));
    ASSERT_FALSE(shares.empty()) << line;
    EXPECT_LE(shares.size(), 5u);
    EXPECT_TRUE(std::is_sorted(shares.rbegin(), shares.rend())) << line;
    EXPECT_LE(std::accumulate(shares.begin(), shares.end(), 0.0), 100.3) << line;
    EXPECT_NEAR(shares.front(), largest_share[kind], 0.051) << line;  // printed to 0.1%
  }
}

// A reference that records no scene (from an earlier version) is taken as it is, unless none
// of its points lies in the solution's leaves of its face.
TEST(CliError, RefusesAReferenceWhosePointsLieOnNoFaceOfTheSolution) {
  test::TempDir dir;
  const std::string solution = (dir.path() / "tp").string();
  ASSERT_EQ(test::run_hrad({"solve", "--oracle", "tp", "--target-elements", "200", "-o", solution}).exit_code, 0);
  ReferencePoint far_away;
  far_away.position = {1e6, 1e6, 1e6}, far_away.normal = {0, 0, 1}, far_away.patch = 0, far_away.face = 0;
  far_away.radiosity = {1, 1, 1};
  write_reference_vtp({far_away, far_away}, dir.path() / "old.vtp");
  const std::string old = (dir.path() / "old.vtp").string();
  auto r = test::run_hrad({"error", solution, old});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(old + ": none of its 2 points lies in the solution's leaves of its face"));
  EXPECT_EQ(r.out, "");
}

TEST(CliSolve, UnwritableOutputFailsBeforeSolving) {
  test::TempDir dir;
  dir.write("blocker", "");
  auto r = test::run_hrad(
      {"solve", "--oracle", "mi", "--target-elements", "100000000", "-o", (dir.path() / "blocker" / "out").string()});
  EXPECT_EQ(r.exit_code, 1);  // at once: a hundred million leaves would take hours
  EXPECT_THAT(r.err, HasSubstr("blocker"));
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

TEST(CliMgf, BadInputNamesFileLineAndIncludesAndWritesNothing) {
  test::TempDir dir;
  std::filesystem::create_directory(dir.path() / "parts");
  dir.write("parts/lamp.mgf", "m glow =\n\ted 100\nv a =\n\tp 0 0 0\nf a b c\n");
  auto scene = dir.write("room.mgf", "# a room\ni parts/lamp.mgf -t 0 0 1\n");
  const auto out = dir.path() / "patches.vtu";
  auto r = run_hrad({"info", scene.string(), "-o", out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("hrad: error: " + (dir.path() / "parts/lamp.mgf").string() +
                               ":5: vertex 'b' is not defined\n  included from " + scene.string() + ":2"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliMgf, InfoListsWhatIsNotModelledAndTheViews) {
  auto r = run_hrad({"info", "office"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("view            overview\nview            chair\n"));
  EXPECT_THAT(r.out, HasSubstr("not modelled    rs (specular reflection): "));
  EXPECT_THAT(r.out, HasSubstr("emitter         'office/ceiling_lights' material 'fluorescent': 2 patch(es)"));
  // Fewer polygons per quarter circle: fewer patches.
  auto coarse = run_hrad({"info", "office", "--curve-divisions", "2"});
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  EXPECT_NE(coarse.out.substr(0, coarse.out.find("dropped")), r.out.substr(0, r.out.find("dropped")));
}

TEST(CliMgf, LinkHrRefusesTheOfficeAtOnceSayingWhy) {
  test::TempDir dir;
  auto r = run_hrad(
      {"solve", "office", "--method", "hr", "--oracle", "tp", "--target-elements", "19000", "-o", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1);
  // Counted, not built: more than half a million links between its 1,515 patches (cut at contacts).
  EXPECT_THAT(r.err, testing::ContainsRegex(
                         "link HR would start from [0-9]{6,7} initial links between the scene's 1[0-9]{3} patches"));
  EXPECT_THAT(r.err, HasSubstr("--method hmcr"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "leaves.vtu"));
}

// Link HR's refusal of a scene of many patches asks for --clustering, which compare takes too.
TEST(CliMgf, CompareTakesTheClusteringThatLinkHrAsksFor) {
  test::TempDir dir;
  auto r = run_hrad({"compare", "office", "--oracles", "tp", "-o", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("Use --clustering"));
  r = run_hrad({"compare", "office", "--clustering", "--oracles", "tp", "--target-elements", "4000", "--panel", "64",
                "--threads", "2", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, testing::ContainsRegex("\\| tp \\| [0-9]+ \\| [0-9]+ \\|"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "tp.vtu"));
}

TEST(CliMgf, CompareRefusesAnUnknownViewBeforeSolving) {
  test::TempDir dir;
  auto r = run_hrad({"compare", "office", "--method", "hmcr", "--view", "kitchen", "-o", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("the scene has no view 'kitchen' (its views: overview, chair)"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

TEST(CliBadBytes, ABinaryFileIsQuotedEscapedAndShort) {
  test::TempDir dir;
  std::string junk =
      "\x7f"
      "ELF\x02\x01\x01";
  for (int k = 0; k < 2000; ++k) junk.push_back(static_cast<char>(k % 251 + 1));
  auto obj = dir.write("binary.obj", junk);
  auto r = run_hrad({"info", obj.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("binary.obj:1: unknown statement '\\x7fELF\\x02\\x01\\x01"));
  EXPECT_LT(r.err.size(), 600u);
  for (char c : r.err) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << static_cast<int>(c);
}

TEST(CliBadBytes, AFaceThatCannotBeMadeIsNamedWithItsReason) {
  test::TempDir dir;
  auto huge = dir.write("huge.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1e300 0\nf 1 2 3\n");
  auto r = run_hrad({"info", huge.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("huge.obj:4: face has a coordinate of 1e+300, beyond 1e+30"));
  auto flat = dir.write("flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n");
  r = run_hrad({"info", flat.string()});
  EXPECT_THAT(r.err, HasSubstr("flat.obj:4: zero area"));
  // A pentagon whose outline crosses itself has no inside to make patches of.
  auto crossing = dir.write("crossing.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 2 1 0\nv 1 2 0\nf 1 2 3 4 5\n");
  r = run_hrad({"info", crossing.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("crossing.obj:6: face crosses itself: its edges 2 and 5 cross"));
}

TEST(CliBadBytes, EachDroppedFaceIsListedWithItsLine) {
  test::TempDir dir;
  const std::string lit = "newmtl light\nKe 1 1 1\n";
  dir.write("lit.mtl", lit);
  auto obj = dir.write("some_flat.obj",
                       "mtllib lit.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 2 2\n"
                       "f 1 2 3\nf 1 4 4\nf 2 2 4\n");
  auto r = run_hrad({"info", obj.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("dropped 2 face(s)"));
  EXPECT_THAT(r.err, HasSubstr("some_flat.obj:8: zero area"));
  EXPECT_THAT(r.err, HasSubstr("some_flat.obj:9: zero area"));
}

}  // namespace
}  // namespace hrad
