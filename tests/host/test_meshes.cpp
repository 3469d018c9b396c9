// Mesh loading: the Solo-12 collision meshes against an independent read of
// their binary STL files, and small STL / OBJ / DAE files written here.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "hycol/error.hpp"
#include "hycol/mesh_loader.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hycol::test::temp_dir;
using hycol::test::write_file;

namespace {

// What a binary STL file says about itself, read without assimp.
struct StlFacts {
  bool binary = false;
  std::uint32_t triangles = 0;
  Eigen::AlignedBox3d bounds;
};

std::uint32_t le_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

float le_f32(const unsigned char* p) {
  const std::uint32_t bits = le_u32(p);
  float f = 0;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

StlFacts read_binary_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  StlFacts facts;
  if (bytes.size() < 84) return facts;
  facts.triangles = le_u32(bytes.data() + 80);
  // These files start with "solid" like ASCII STL; the size is what proves them binary.
  facts.binary = bytes.size() == 84 + 50 * static_cast<std::size_t>(facts.triangles);
  if (!facts.binary) return facts;
  for (std::size_t t = 0; t < facts.triangles; ++t) {
    const unsigned char* record = bytes.data() + 84 + 50 * t;
    for (int v = 0; v < 3; ++v) {
      const unsigned char* p = record + 12 + 12 * v;  // skip the normal
      facts.bounds.extend(Eigen::Vector3d(le_f32(p), le_f32(p + 4), le_f32(p + 8)));
    }
  }
  return facts;
}

Eigen::AlignedBox3d vertex_bounds(const hycol::TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  return box;
}

void expect_box_near(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                     double tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(box.min()[i], min[i], tol) << what << " min[" << i << "]";
    EXPECT_NEAR(box.max()[i], max[i], tol) << what << " max[" << i << "]";
  }
}

// Every triangle index is a valid vertex index.
void expect_indices_valid(const hycol::TriangleMesh& mesh) {
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t) ASSERT_LT(i, mesh.vertices.size());
}

const hycol::Mesh* element_mesh(const hycol::Model& model, const std::string& link) {
  const int l = model.link_index(link);
  if (l < 0 || model.links[static_cast<std::size_t>(l)].collision.empty()) return nullptr;
  const int e = model.links[static_cast<std::size_t>(l)].collision.front();
  return std::get_if<hycol::Mesh>(&model.collision[static_cast<std::size_t>(e)].shape);
}

// ---------------------------------------------------------------- Solo-12

TEST(SoloMeshes, EveryCollisionMeshMatchesItsStlHeader) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const hycol::Model& model = robot.model;
  ASSERT_EQ(model.collision.size(), 17u);  // one mesh per link
  for (const hycol::CollisionElement& element : model.collision) {
    SCOPED_TRACE(element.name);
    const auto* mesh = std::get_if<hycol::Mesh>(&element.shape);
    ASSERT_NE(mesh, nullptr) << "every Solo-12 collision element is a mesh";
    ASSERT_NE(mesh->data, nullptr);
    EXPECT_EQ(fs::path(mesh->path).extension(), ".stl");
    const StlFacts facts = read_binary_stl(mesh->path);
    ASSERT_TRUE(facts.binary) << mesh->path << " is not a well-formed binary STL";
    ASSERT_GT(facts.triangles, 0u);
    EXPECT_EQ(hycol::triangle_count(element.shape), facts.triangles) << mesh->path;
    EXPECT_EQ(mesh->data->triangles.size(), facts.triangles);
    expect_indices_valid(*mesh->data);
    // The URDF has no scale: the vertices are the file's floats, exactly.
    EXPECT_EQ(mesh->scale, Eigen::Vector3d::Ones());
    expect_box_near(vertex_bounds(*mesh->data), facts.bounds.min(), facts.bounds.max(), 0.0, mesh->path);
  }
}

TEST(SoloMeshes, KnownTriangleCounts) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const hycol::Mesh* base = element_mesh(robot.model, "base_link");
  const hycol::Mesh* fl_upper = element_mesh(robot.model, "FL_UPPER_LEG");
  ASSERT_NE(base, nullptr);
  ASSERT_NE(fl_upper, nullptr);
  EXPECT_EQ(base->data->triangles.size(), 5472u);
  EXPECT_EQ(fl_upper->data->triangles.size(), 3114u);
  EXPECT_EQ(fs::path(base->path).filename(), "solo_12_base.stl");
  EXPECT_EQ(fs::path(fl_upper->path).filename(), "solo_upper_leg_left_side.stl");
}

TEST(SoloMeshes, SameFileIsLoadedOnce) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  // FL and HL upper legs use the same left-side mesh file.
  const hycol::Mesh* fl = element_mesh(robot.model, "FL_UPPER_LEG");
  const hycol::Mesh* hl = element_mesh(robot.model, "HL_UPPER_LEG");
  const hycol::Mesh* fr = element_mesh(robot.model, "FR_UPPER_LEG");
  ASSERT_TRUE(fl && hl && fr);
  EXPECT_EQ(fl->path, hl->path);
  EXPECT_EQ(fl->data.get(), hl->data.get());
  EXPECT_NE(fl->data.get(), fr->data.get());
}

// ---------------------------------------------------------------- small files

// Tetrahedron with vertices 0, x = 1, y = 2, z = 3 (outward facing).
const char* const kAsciiStl = R"(solid tet
facet normal 0 0 -1
  outer loop
    vertex 0 0 0
    vertex 0 2 0
    vertex 1 0 0
  endloop
endfacet
facet normal 0 -1 0
  outer loop
    vertex 0 0 0
    vertex 1 0 0
    vertex 0 0 3
  endloop
endfacet
facet normal -1 0 0
  outer loop
    vertex 0 0 0
    vertex 0 0 3
    vertex 0 2 0
  endloop
endfacet
facet normal 0.857 0.429 0.286
  outer loop
    vertex 1 0 0
    vertex 0 2 0
    vertex 0 0 3
  endloop
endfacet
endsolid tet
)";

// Cube [1, 2] x [-1, 0] x [0, 1] with quad faces: assimp triangulates them.
const char* const kObjCube = R"(# cube
v 1 -1 0
v 2 -1 0
v 2 0 0
v 1 0 0
v 1 -1 1
v 2 -1 1
v 2 0 1
v 1 0 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)";

// The same tetrahedron as the STL, in a COLLADA file whose unit and up axis
// are parameters.
std::string dae_tetrahedron(const std::string& asset) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>)" + asset +
         R"(</asset>
  <library_geometries>
    <geometry id="tet" name="tet">
      <mesh>
        <source id="tet-pos">
          <float_array id="tet-pos-array" count="12">0 0 0 1 0 0 0 2 0 0 0 3</float_array>
          <technique_common>
            <accessor source="#tet-pos-array" count="4" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="tet-vtx"><input semantic="POSITION" source="#tet-pos"/></vertices>
        <triangles count="4">
          <input semantic="VERTEX" source="#tet-vtx" offset="0"/>
          <p>0 2 1 0 1 3 0 3 2 1 2 3</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="tet-node" name="tet-node"><instance_geometry url="#tet"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
}

const Eigen::Vector3d kTetMax(1, 2, 3);

TEST(SmallMeshes, AsciiStl) {
  const std::string path = temp_dir("stl") + "/tet.stl";
  write_file(path, kAsciiStl);
  const auto mesh = hycol::load_mesh(path, Eigen::Vector3d::Ones());
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->triangles.size(), 4u);
  expect_indices_valid(*mesh);
  expect_box_near(vertex_bounds(*mesh), Eigen::Vector3d::Zero(), kTetMax, 1e-12, "unit scale");

  const Eigen::Vector3d scale(2, 3, 0.5);
  const auto scaled = hycol::load_mesh(path, scale);
  EXPECT_EQ(scaled->triangles.size(), 4u);
  expect_box_near(vertex_bounds(*scaled), Eigen::Vector3d::Zero(), kTetMax.cwiseProduct(scale), 1e-12, "scaled");
}

TEST(SmallMeshes, ObjQuadsAreTriangulated) {
  const std::string path = temp_dir("obj") + "/cube.obj";
  write_file(path, kObjCube);
  const auto mesh = hycol::load_mesh(path, Eigen::Vector3d::Ones());
  EXPECT_EQ(mesh->triangles.size(), 12u);  // 6 quads
  expect_indices_valid(*mesh);
  expect_box_near(vertex_bounds(*mesh), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(2, 0, 1), 1e-12, "unit scale");

  // Scaling is about the file's origin, not the mesh centre: the bounds move.
  const Eigen::Vector3d scale(3, 2, 0.5);
  const auto scaled = hycol::load_mesh(path, scale);
  EXPECT_EQ(scaled->triangles.size(), 12u);
  expect_box_near(vertex_bounds(*scaled), Eigen::Vector3d(3, -2, 0), Eigen::Vector3d(6, 0, 0.5), 1e-12, "scaled");
}

// assimp 5.2.5 (Debian 12) puts the COLLADA <unit meter="..."> factor into the
// root node transform; load_mesh bakes the node transforms into the vertices
// (aiProcess_PreTransformVertices), so the unit IS honoured: a file in
// millimetres comes out in metres. assimp would also rotate Z_UP files into its
// own Y-up convention; load_mesh turns that off
// (AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION) because URDF tools (RViz,
// MoveIt's geometric_shapes) use the file's axes as they are, so <up_axis>
// changes nothing.
TEST(SmallMeshes, DaeUnitIsHonoured) {
  const std::string dir = temp_dir("dae");
  write_file(dir + "/mm.dae", dae_tetrahedron(R"(<unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis>)"));
  write_file(dir + "/m.dae", dae_tetrahedron("<up_axis>Z_UP</up_axis>"));

  const auto metres = hycol::load_mesh(dir + "/m.dae", Eigen::Vector3d::Ones());
  EXPECT_EQ(metres->triangles.size(), 4u);
  expect_indices_valid(*metres);
  expect_box_near(vertex_bounds(*metres), Eigen::Vector3d::Zero(), kTetMax, 1e-9, "no <unit>: metres");

  const auto mm = hycol::load_mesh(dir + "/mm.dae", Eigen::Vector3d::Ones());
  EXPECT_EQ(mm->triangles.size(), 4u);
  expect_box_near(vertex_bounds(*mm), Eigen::Vector3d::Zero(), 0.001 * kTetMax, 1e-9, "millimetres");

  // The URDF scale comes on top of the unit.
  const Eigen::Vector3d scale(2, 3, 0.5);
  const auto scaled = hycol::load_mesh(dir + "/mm.dae", scale);
  expect_box_near(vertex_bounds(*scaled), Eigen::Vector3d::Zero(), 0.001 * kTetMax.cwiseProduct(scale), 1e-9,
                  "millimetres, scaled");
}

TEST(SmallMeshes, DaeUpAxisDoesNotRotate) {
  const std::string dir = temp_dir("dae-up");
  for (const char* up : {"Z_UP", "Y_UP", "X_UP"}) {
    SCOPED_TRACE(up);
    const std::string path = dir + "/" + up + ".dae";
    write_file(path, dae_tetrahedron(std::string("<up_axis>") + up + "</up_axis>"));
    const auto mesh = hycol::load_mesh(path, Eigen::Vector3d::Ones());
    expect_box_near(vertex_bounds(*mesh), Eigen::Vector3d::Zero(), kTetMax, 1e-9, up);
  }
}

TEST(SmallMeshes, MeshCacheSharesSameFileAndScale) {
  const std::string path = temp_dir("cache") + "/tet.stl";
  write_file(path, kAsciiStl);
  hycol::MeshCache cache;
  const auto a = cache.get(path, Eigen::Vector3d::Ones());
  const auto b = cache.get(path, Eigen::Vector3d::Ones());
  const auto c = cache.get(path, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  EXPECT_NEAR(vertex_bounds(*c).max().z(), 6.0, 1e-12);
}

// ---------------------------------------------------------------- errors

void expect_input_error_naming(const std::string& path, const std::string& fragment) {
  try {
    hycol::load_mesh(path, Eigen::Vector3d::Ones());
    ADD_FAILURE() << "no exception for " << path;
  } catch (const hycol::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(MeshErrors, MissingFileNamesThePath) {
  const std::string path = temp_dir("missing") + "/no_such_mesh.stl";
  expect_input_error_naming(path, "not found");
}

TEST(MeshErrors, DirectoryIsNotAMesh) {
  const std::string dir = temp_dir("dir") + "/folder.stl";
  fs::create_directories(dir);
  expect_input_error_naming(dir, "not found");
}

TEST(MeshErrors, FileWithoutTrianglesIsRejected) {
  const std::string dir = temp_dir("lines");
  // Only a polyline: the loader drops points and lines, leaving nothing.
  write_file(dir + "/lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n");
  expect_input_error_naming(dir + "/lines.obj", ":");
}

TEST(MeshErrors, UnreadableFileIsRejected) {
  const std::string dir = temp_dir("garbage");
  write_file(dir + "/garbage.dae", "<COLLADA><this is not xml");
  expect_input_error_naming(dir + "/garbage.dae", ":");
}

}  // namespace
