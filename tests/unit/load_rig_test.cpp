// load_rig: a rig description with its glTF mesh, resolved relative to the description.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;

// Two triangles (a unit square) and one shape that lifts vertex 2.
oris::importer::BlendshapeRig square_rig() {
  oris::importer::BlendshapeRig rig;
  rig.neutral.resize(4, 3);
  rig.neutral << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  rig.triangles.resize(2, 3);
  rig.triangles << 0, 1, 2, 0, 2, 3;
  rig.shape_names = {"jawOpen"};
  rig.deltas.assign(1, oris::importer::Vertices::Zero(4, 3));
  rig.deltas[0](2, 2) = 0.5;
  rig.unit_m = 1.0;  // the glTF says metres; the description below says centimetres
  return rig;
}

oris::importer::RigDescription square_description(const std::string& mesh) {
  oris::importer::RigDescription d;
  d.mesh = mesh;
  d.mesh_name = "face";
  d.unit_m = 0.01;
  d.markers.push_back({"m0", {0, 1, 2}, {0.25, 0.25, 0.5}});
  d.contours["lip_upper"].candidates.push_back({{0, 1, 2}, 1});
  d.contours["lip_lower"].candidates.push_back({{0, 3, 2}, -1});
  d.shape_bounds["jawOpen"] = {0.0, 1.0};
  return d;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("oris_load_rig_" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(path);
    fs::create_directories(path / "meshes");
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST(LoadRig, ResolvesTheMeshBesideTheDescriptionAndTakesItsUnits) {
  TempDir dir;
  oris::importer::save_rig_glb(square_rig(), (dir.path / "meshes" / "square.glb").string(), "face");
  const std::string rig_json = (dir.path / "square.rig.json").string();
  oris::importer::write_rig_description(square_description("meshes/square.glb"), rig_json);

  const fs::path cwd = fs::current_path();
  fs::current_path(fs::temp_directory_path());  // the mesh path must not depend on the working folder
  const oris::importer::LoadedRig loaded = oris::importer::load_rig(rig_json);
  fs::current_path(cwd);

  EXPECT_EQ(loaded.rig.vertex_count(), 4);
  EXPECT_EQ(loaded.rig.shape_names, std::vector<std::string>{"jawOpen"});
  EXPECT_DOUBLE_EQ(loaded.rig.deltas[0](2, 2), 0.5);
  EXPECT_EQ(loaded.rig.unit_m, 0.01);
  EXPECT_EQ(loaded.description.markers[0].name, "m0");
  EXPECT_EQ(loaded.description.bounds_of("jawOpen"), std::make_pair(0.0, 1.0));
}

TEST(LoadRig, MissingMeshNamesTheDescription) {
  TempDir dir;
  const std::string rig_json = (dir.path / "square.rig.json").string();
  oris::importer::write_rig_description(square_description("meshes/absent.glb"), rig_json);
  try {
    oris::importer::load_rig(rig_json);
    FAIL() << "no InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), rig_json);
    EXPECT_EQ(e.path(), "mesh");
    EXPECT_NE(std::string(e.what()).find("absent.glb"), std::string::npos) << e.what();
  }
}

TEST(LoadRig, ValidatesTheDescriptionAgainstTheMesh) {
  TempDir dir;
  oris::importer::save_rig_glb(square_rig(), (dir.path / "meshes" / "square.glb").string(), "face");
  const std::string rig_json = (dir.path / "square.rig.json").string();
  oris::importer::RigDescription d = square_description("meshes/square.glb");
  d.fixed_vertices = {0, 4};  // the mesh has 4 vertices
  oris::importer::write_rig_description(d, rig_json);
  try {
    oris::importer::load_rig(rig_json);
    FAIL() << "no InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), rig_json);
    EXPECT_EQ(e.path(), "fixed_vertices[1]");
  }
}

}  // namespace
