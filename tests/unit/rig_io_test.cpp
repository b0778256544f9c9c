// rig_io: glTF rigs saved and loaded back, OBJ meshes and OBJ-per-shape rigs, `oris rig from-obj`.
#include "oris/importer/formats/rig_gltf_io.h"
#include "oris/importer/formats/rig_obj_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::importer::BlendshapeRig;
using oris::importer::InputError;

// A fresh folder for one test, removed afterwards.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("oris_rig_io_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name, const std::string& text = "") const {
    const std::string p = (path / name).string();
    if (!text.empty()) std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

// The error `f` throws (fails the test when it throws none).
template <class F>
InputError input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", "", "");
}

// A 2 x 2-quad grid (9 vertices, 8 triangles) with 3 shapes: one sparse, one dense, one zero.
BlendshapeRig grid_rig() {
  BlendshapeRig rig;
  rig.neutral.resize(9, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) rig.neutral.row(y * 3 + x) << x, y, 0.25 * x * y;
  rig.triangles.resize(8, 3);
  int f = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      rig.triangles.row(f++) << a, a + 1, a + 4;
      rig.triangles.row(f++) << a, a + 4, a + 3;
    }
  rig.shape_names = {"jawOpen", "mouthSmile_L", "tongueOut"};
  rig.deltas.assign(3, oris::importer::Vertices::Zero(9, 3));
  rig.deltas[0](4, 2) = -0.5;
  for (int v = 0; v < 9; ++v) rig.deltas[1].row(v) << 0.125 * v, 1.0, -2.0;
  rig.unit_m = 0.01;
  return rig;
}

TEST(RigIo, SaveThenLoadGivesTheSameRig) {
  TempDir dir("roundtrip");
  const BlendshapeRig in = grid_rig();
  const std::string path = dir.file("rig.glb");
  oris::importer::save_rig_glb(in, path, "actor");
  const BlendshapeRig out = oris::importer::load_rig_gltf(path, "actor");
  EXPECT_EQ(out.neutral, in.neutral);  // values exact in float
  EXPECT_EQ(out.triangles, in.triangles);
  EXPECT_EQ(out.shape_names, in.shape_names);
  ASSERT_EQ(out.deltas.size(), 3u);
  for (size_t s = 0; s < 3; ++s) EXPECT_EQ(out.deltas[s], in.deltas[s]) << in.shape_names[s];
  EXPECT_DOUBLE_EQ(out.unit_m, 0.01);
  EXPECT_EQ(oris::importer::load_rig_gltf(path).vertex_count(), 9);  // the only mesh, without a name
  // Atomic: nothing but the rig is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);
}

TEST(RigIo, ErrorsNameTheFileAndField) {
  TempDir dir("errors");
  const std::string path = dir.file("rig.glb");
  oris::importer::save_rig_glb(grid_rig(), path);
  const InputError e = input_error_of([&] { oris::importer::load_rig_gltf(path, "nose"); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.path(), "meshes");
  EXPECT_NE(e.expected().find("'face'"), std::string::npos) << e.what();

  const std::string missing = dir.file("missing.glb");
  EXPECT_EQ(input_error_of([&] { oris::importer::load_rig_gltf(missing); }).file(), missing);

  BlendshapeRig bad = grid_rig();
  bad.triangles(3, 1) = 9;
  EXPECT_EQ(input_error_of([&] { oris::importer::save_rig_glb(bad, dir.file("bad.glb")); }).path(), "rig.triangles[3]");
  EXPECT_FALSE(fs::exists(dir.path / "bad.glb"));
  EXPECT_THROW(oris::importer::save_rig_glb(grid_rig(), (dir.path / "no" / "such" / "dir" / "x.glb").string()), InputError);
}

TEST(ObjIo, TriangulatesQuadsAndNgonsAsFansKeepingTheWinding) {
  TempDir dir("obj");
  const std::string path = dir.file("mesh.obj",
                                    "# a comment\r\n"
                                    "mtllib x.mtl\n"
                                    "o thing\n"
                                    "v 0 0 0\n"
                                    "v 1.5 0 -2e-1\r\n"
                                    "  v\t1 1 0 0.5 0.5 0.5\n"  // vertex colours after x y z are ignored
                                    "v +0 1 0\n"
                                    "v 2 0.5 0\n"
                                    "vt 0.5 0.5\n"
                                    "vn 0 0 1\n"
                                    "g group\n"
                                    "usemtl skin\n"
                                    "s 1\n"
                                    "f 1/1/1 2/1/1 3/1/1 4/1/1\n"   // quad -> (1 2 3) (1 3 4)
                                    "f 2//1 5//1 3//1\n"            // v//vn
                                    "f -5/1 -4/1 -1/1 -2/1 -3/1\n"  // pentagon, relative: 1 2 5 4 3
                                    "l 1 2\n");
  const oris::importer::ObjMesh mesh = oris::importer::load_obj(path);
  ASSERT_EQ(mesh.positions.rows(), 5);
  EXPECT_EQ(mesh.positions.row(1), Eigen::RowVector3d(1.5, 0, -0.2));
  EXPECT_EQ(mesh.positions.row(2), Eigen::RowVector3d(1, 1, 0));
  EXPECT_EQ(mesh.positions.row(3), Eigen::RowVector3d(0, 1, 0));
  oris::importer::Triangles expected(6, 3);
  expected << 0, 1, 2,  //
      0, 2, 3,          //
      1, 4, 2,          //
      0, 1, 4,          //
      0, 4, 3,          //
      0, 3, 2;
  EXPECT_EQ(mesh.triangles, expected);
}

TEST(ObjIo, BadRecordsNameTheLine) {
  TempDir dir("objbad");
  auto error = [&](const std::string& text) {
    return input_error_of([&] { oris::importer::load_obj(dir.file("bad.obj", text)); });
  };
  InputError e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_EQ(e.path(), "line 4");
  EXPECT_NE(e.expected().find("within 1..3, found 4"), std::string::npos) << e.what();
  EXPECT_EQ(error("v 0 0 0\nv 1 zero 0\n").path(), "line 2");
  EXPECT_EQ(error("v 0 0 0\nv 1 0 nan\n").path(), "line 2");
  EXPECT_EQ(error("v 0 0 0\nv 1 0 0\nf 1 2\n").path(), "line 3");
  EXPECT_EQ(error("v 0 0 0\nf 1 -2 1\n").path(), "line 2");
  EXPECT_EQ(error("v 0 0 0\nf 1 0 1\n").path(), "line 2");
  EXPECT_EQ(error("# nothing\n").path(), "v");
  EXPECT_EQ(input_error_of([&] { oris::importer::load_obj(dir.file("absent.obj")); }).file(), dir.file("absent.obj"));
}

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n";

TEST(ObjIo, ObjRigDeltasAreShapeMinusNeutral) {
  TempDir dir("objrig");
  const std::string neutral = dir.file("neutral.obj", kTriangleObj);
  const std::string smile = dir.file("smile.obj", "v 0 0 0\nv 1 0 0.5\nv 0 1 0\nv 1 1 -1\nf 1 2 3\n");
  const std::string blink = dir.file("blink.obj", "v 0.25 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n");
  std::vector<size_t> progress;
  const BlendshapeRig rig = oris::importer::load_obj_rig(neutral, {smile, blink}, 0.01, [&](size_t done, size_t total) {
    EXPECT_EQ(total, 3u);
    progress.push_back(done);
  });
  EXPECT_EQ(progress, (std::vector<size_t>{1, 2, 3}));
  EXPECT_EQ(rig.shape_names, (std::vector<std::string>{"smile", "blink"}));
  EXPECT_EQ(rig.triangles.rows(), 2);  // from the neutral
  EXPECT_EQ(rig.deltas[0].row(1), Eigen::RowVector3d(0, 0, 0.5));
  EXPECT_EQ(rig.deltas[0].row(3), Eigen::RowVector3d(0, 0, -1));
  EXPECT_EQ(rig.deltas[0].row(0), Eigen::RowVector3d(0, 0, 0));
  EXPECT_EQ(rig.deltas[1].row(0), Eigen::RowVector3d(0.25, 0, 0));
  EXPECT_DOUBLE_EQ(rig.unit_m, 0.01);
}

TEST(ObjIo, ObjRigVertexCountMismatchNamesTheShapeAndBothCounts) {
  TempDir dir("objmismatch");
  const std::string neutral = dir.file("neutral.obj", kTriangleObj);
  const std::string short_shape = dir.file("jawOpen.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const InputError e = input_error_of([&] { oris::importer::load_obj_rig(neutral, {short_shape}, 1.0); });
  EXPECT_EQ(e.file(), short_shape);
  EXPECT_NE(e.expected().find("4 vertices like the neutral"), std::string::npos) << e.what();
  EXPECT_NE(e.expected().find("found 3"), std::string::npos) << e.what();
}

// `oris rig from-obj` end to end, when the test runs under CTest (which sets ORIS_EXE).
TEST(RigFromObjCli, WritesAGlbWithTheShapesInOrder) {
  const char* exe = std::getenv("ORIS_EXE");
  if (!exe || !fs::exists(exe)) GTEST_SKIP() << "ORIS_EXE not set (run through ctest)";
  TempDir dir("cli");
  dir.file("neutral.obj", kTriangleObj);
  dir.file("b.obj", "v 0 0 1\nv 1 0 0\nv 0 1 0\nv 1 1 0\n");
  dir.file("a.obj", "v 0 0 0\nv 1 0 2\nv 0 1 0\nv 1 1 0\n");
  const std::string out = (dir.path / "out" / "rig.glb").string();
  const std::string base = std::string(exe) + " rig from-obj " + dir.path.string() + " --neutral neutral.obj --quiet";
  ASSERT_EQ(std::system((base + " --unit-m 0.01 --out " + out + " > /dev/null").c_str()), 0);
  BlendshapeRig rig = oris::importer::load_rig_gltf(out);
  EXPECT_EQ(rig.shape_names, (std::vector<std::string>{"a", "b"}));  // default: sorted, neutral left out
  EXPECT_EQ(rig.deltas[0](1, 2), 2.0);
  EXPECT_EQ(rig.deltas[1](0, 2), 1.0);
  EXPECT_DOUBLE_EQ(rig.unit_m, 0.01);

  dir.file("list.txt", "# the order I want\nb\na.obj\n");
  ASSERT_EQ(std::system((base + " --shapes @" + dir.file("list.txt") + " --out " + out + " > /dev/null").c_str()), 0);
  rig = oris::importer::load_rig_gltf(out);
  EXPECT_EQ(rig.shape_names, (std::vector<std::string>{"b", "a"}));
  EXPECT_DOUBLE_EQ(rig.unit_m, 1.0);

  ASSERT_EQ(std::system((base + " --shapes a --mesh-name head --out " + out + " > /dev/null").c_str()), 0);
  EXPECT_EQ(oris::importer::load_rig_gltf(out, "head").shape_names, (std::vector<std::string>{"a"}));

  // Bad input exits 1 and leaves the old output; bad usage exits 2.
  dir.file("c.obj", "v 0 0 0\n");
  const int bad = std::system((base + " --shapes a,c --out " + out + " 2> /dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(bad), 1);
  EXPECT_EQ(oris::importer::load_rig_gltf(out, "head").shape_names, (std::vector<std::string>{"a"}));
  EXPECT_EQ(WEXITSTATUS(std::system((base + " 2> /dev/null").c_str())), 2);  // no --out
}

}  // namespace
