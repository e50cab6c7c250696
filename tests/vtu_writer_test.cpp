#include "io/vtu_writer.h"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <fstream>

#include "io/scene_reader.h"
#include "tests/support.h"

namespace hrad {
namespace {

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::filesystem::path& path) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

class PatchesVtu : public testing::TestWithParam<bool> {};

TEST_P(PatchesVtu, RoundTripsEveryArray) {
  Scene scene = read_scene("cornell_box");
  test::TempDir dir;
  auto path = dir.path() / "patches.vtu";
  VtuOptions options;
  options.ascii = GetParam();
  options.metadata = {{"scene", "cornell_box"}};
  write_patches_vtu(scene, path, options);

  std::ifstream raw(path);
  std::string head((std::istreambuf_iterator<char>(raw)), {});
  EXPECT_EQ(head.find("vtkZLibDataCompressor") != std::string::npos, !options.ascii);

  auto grid = read_vtu(path);
  ASSERT_EQ(grid->GetNumberOfCells(), static_cast<vtkIdType>(scene.patches.size()));
  auto* cells = grid->GetCellData();
  auto array = [&](const char* name, int components) {
    vtkDataArray* a = cells->GetArray(name);
    EXPECT_NE(a, nullptr) << name;
    if (a) {
      EXPECT_EQ(a->GetNumberOfComponents(), components) << name;
    }
    return a;
  };
  vtkDataArray *rho = array("reflectance", 3), *e = array("emission", 3), *area = array("area", 1),
               *normal = array("normal", 3), *id = array("patch_id", 1);
  ASSERT_TRUE(rho && e && area && normal && id);
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    const Patch& p = scene.patches[c];
    const Material& m = scene.material(p);
    EXPECT_EQ(grid->GetCellType(c), p.shape.count == 3 ? VTK_TRIANGLE : VTK_QUAD);
    EXPECT_DOUBLE_EQ(rho->GetComponent(c, 1), m.reflectance.g);
    EXPECT_DOUBLE_EQ(e->GetComponent(c, 0), m.emission.r);
    EXPECT_DOUBLE_EQ(area->GetComponent(c, 0), p.area);
    EXPECT_DOUBLE_EQ(normal->GetComponent(c, 2), p.normal.z);
    EXPECT_EQ(id->GetComponent(c, 0), c);
    double point[3];
    grid->GetPoint(grid->GetCell(c)->GetPointId(0), point);
    EXPECT_DOUBLE_EQ(point[0], p.shape.vertex[0].x);
  }
  auto* meta = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("scene"));
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(meta->GetValue(0), "cornell_box");
}

INSTANTIATE_TEST_SUITE_P(Encodings, PatchesVtu, testing::Values(false, true),
                         [](const auto& info) { return info.param ? "ascii" : "binary_zlib"; });

TEST(PatchesVtu, AFailedWriteLeavesNoFile) {
  Scene scene = read_scene("cornell_box");
  test::TempDir dir;
  auto path = dir.path() / "missing_dir" / "patches.vtu";
  EXPECT_THROW(write_patches_vtu(scene, path), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace hrad
