// Meshes through assimp: real third-party files, odd files, hostile files.
#include "engine/scenario/mesh.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_files.hpp"

namespace wire::engine {
namespace {

std::string asset(const std::string& rel) { return test::repo_path("assets/third_party/" + rel); }

void expect_extent(const TriMesh& m, double x, double y, double z, double tol = 0.01) {
  const Vec3 e = m.extent();
  EXPECT_NEAR(e.x, x, tol);
  EXPECT_NEAR(e.y, y, tol);
  EXPECT_NEAR(e.z, z, tol);
}

TEST(Mesh, ColladaUnitsAndZUpAreHonoured) {
  // Centimetre COLLADA files, Z up: sizes in metres as the assets README lists.
  expect_extent(load_mesh(asset("aws-small-warehouse/ShelfD_01_visual.dae")), 3.92, 0.88, 2.61);
  expect_extent(load_mesh(asset("aws-small-warehouse/ShelfE_01_collision.dae")), 3.92, 0.88, 2.61 - 0.03, 0.05);
  expect_extent(load_mesh(asset("aws-small-warehouse/Bucket_01_collision.dae")), 0.94, 1.22, 1.40);
  expect_extent(load_mesh(asset("aws-small-warehouse/ClutteringA_01_collision.dae")), 2.16, 2.00, 1.09, 0.02);
  expect_extent(load_mesh(asset("aws-small-warehouse/PalletJackB_01_collision.dae")), 1.16, 0.54, 0.97);
}

TEST(Mesh, MissingTexturesAreWarningsNotErrors) {
  const TriMesh m = load_mesh(asset("aws-small-warehouse/ShelfD_01_visual.dae"));
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find("not found"), std::string::npos);
  EXPECT_GT(m.triangles.size(), 100u);
}

TEST(Mesh, ObjStlAndGltf) {
  expect_extent(load_mesh(asset("mujoco-testdata/box.obj")), 1, 1, 1, 1e-6);
  expect_extent(load_mesh(asset("mujoco-testdata/cube.stl")), 2, 2, 2, 1e-6);
  expect_extent(load_mesh(asset("khronos/Box.gltf")), 1, 1, 1, 1e-6);
  expect_extent(load_mesh(test::repo_path("assets/shelf.obj")), 1.2, 1.0, 2.4, 1e-6);
}

TEST(Mesh, OddButValidFilesLoad) {
  EXPECT_NO_THROW(load_mesh(asset("mujoco-testdata/duplicate_vertices.stl")));
  // A face naming a vertex twice: loads, or is refused cleanly; never crashes.
  try {
    load_mesh(asset("mujoco-testdata/malformed_face.obj"));
  } catch (const MeshError& e) {
    SUCCEED() << e.what();
  }
}

TEST(Mesh, GltfYUpBecomesZUp) {
  test::ScratchDir dir;
  // A 1 x 2 x 3 box in glTF's frame (y up): 2 m tall there, so 2 m in z here.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 2 0\nv 0 2 0\nv 0 0 3\nv 1 0 3\nv 1 2 3\nv 0 2 3\n"
                          "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n";
  const TriMesh as_obj = load_mesh(dir.write("b.obj", obj));
  expect_extent(as_obj, 1, 2, 3, 1e-9);
  const std::string gltf = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":60,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAAEAAAAAAAAAAAAAAAAAAAEBAAAABAAIAAAABAAMA"}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":12}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,2,3]},
              {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}]})";
  const TriMesh m = load_mesh(dir.write("b.gltf", gltf));
  expect_extent(m, 1, 3, 2, 1e-6);
}

TEST(Mesh, BadFilesAreMeshErrors) {
  test::ScratchDir dir;
  EXPECT_THROW(load_mesh(dir.path().string() + "/none.obj"), MeshError);
  EXPECT_THROW(load_mesh(dir.write("empty.obj", "")), MeshError);
  EXPECT_THROW(load_mesh(dir.write("text.obj", "this is not a mesh\nat all\n")), MeshError);
  EXPECT_THROW(load_mesh(dir.write("model.fbx", "Kaydara FBX Binary")), MeshError);
  std::string junk;
  for (int i = 0; i < 20000; ++i) junk.push_back(static_cast<char>((i * 2654435761u) >> 13));
  for (const char* name : {"junk.stl", "junk.dae", "junk.glb", "junk.gltf", "junk.obj"})
    EXPECT_THROW(load_mesh(dir.write(name, junk)), MeshError) << name;
  // A binary STL that claims a million triangles but holds three.
  std::string stl(80, ' ');
  const uint32_t n = 1000000;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(3 * 50, '\0');
  EXPECT_THROW(load_mesh(dir.write("short.stl", stl)), MeshError);
  EXPECT_THROW(load_mesh(dir.path().string()), MeshError);
}

TEST(Mesh, TruncatedColladaIsAnError) {
  test::ScratchDir dir;
  std::ifstream in(asset("aws-small-warehouse/Bucket_01_collision.dae"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THROW(load_mesh(dir.write("cut.dae", text.substr(0, text.size() / 2))), MeshError);
}

TEST(Mesh, IsolatedAndInProcessImportsAgree) {
  const std::string path = asset("aws-small-warehouse/Bucket_01_collision.dae");
  const TriMesh a = load_mesh(path), b = load_mesh_in_process(path);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles, b.triangles);
  for (size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
}

TEST(Mesh, FromMemory) {
  const std::string obj = "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 0.5\nf 1 2 3\nf 1 2 4\n";
  const TriMesh m = load_mesh_from_memory(obj.data(), obj.size(), "obj");
  expect_extent(m, 2, 1, 0.5, 1e-9);
  EXPECT_THROW(load_mesh_from_memory(obj.data(), obj.size(), "3ds"), MeshError);
}

// The 1 x 2 x 3 box of GltfYUpBecomesZUp with its buffer in a file of its own.
std::string box_gltf(const std::string& buffer_uri) {
  return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":60,"uri":")" + buffer_uri + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":12}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,2,3]},
              {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}]})";
}

std::string box_buffer() {
  const float v[12] = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3};
  const uint16_t i[6] = {0, 1, 2, 0, 1, 3};
  return std::string(reinterpret_cast<const char*>(v), sizeof v) + std::string(reinterpret_cast<const char*>(i), sizeof i);
}

std::string mesh_error(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded";
  return "";
}

// Every file a mesh pulls in stays inside its folder, is a regular file and
// counts toward the 256 MiB limit before it is read (issue 15, defect 2).
TEST(MeshReferences, InsideTheFolderLoad) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "assets" / "bin");
  dir.write("assets/bin/box.bin", box_buffer());
  expect_extent(load_mesh(dir.write("assets/box.gltf", box_gltf("bin/box.bin"))), 1, 3, 2, 1e-6);
  // A link that stays inside is fine.
  std::filesystem::create_symlink("bin/box.bin", dir.path() / "assets" / "link.bin");
  expect_extent(load_mesh(dir.write("assets/linked.gltf", box_gltf("link.bin"))), 1, 3, 2, 1e-6);
  dir.write("assets/box.mtl", "newmtl grey\nKd 0.5 0.5 0.5\n");
  const std::string obj = "mtllib box.mtl\nusemtl grey\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";
  expect_extent(load_mesh(dir.write("assets/box.obj", obj)), 1, 1, 1, 1e-9);
  // A material library that is not there is no reference to refuse: nothing is read.
  expect_extent(load_mesh(dir.write("assets/nomtl.obj", "mtllib absent.mtl\n" + obj.substr(obj.find('\n') + 1))), 1, 1, 1, 1e-9);
}

TEST(MeshReferences, OutsideTheFolderAreRefused) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "assets");
  dir.write("secret.bin", box_buffer());  // a readable file, one folder up
  for (const char* uri : {"../secret.bin", "../../../../../../../../../../etc/passwd"}) {
    const std::string why = mesh_error(dir.write("assets/out.gltf", box_gltf(uri)));
    EXPECT_NE(why.find("outside its folder"), std::string::npos) << uri << ": " << why;
  }
  // assimp reads an absolute uri below the file's folder: not found there.
  mesh_error(dir.write("assets/abs.gltf", box_gltf((dir.path() / "secret.bin").string())));
  std::filesystem::create_symlink(dir.path() / "secret.bin", dir.path() / "assets" / "escape.bin");
  EXPECT_NE(mesh_error(dir.write("assets/sym.gltf", box_gltf("escape.bin"))).find("outside its folder"), std::string::npos);
  const std::string obj = "mtllib ../../../../../../../../etc/passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";
  EXPECT_NE(mesh_error(dir.write("assets/out.obj", obj)).find("outside its folder"), std::string::npos);
  // The committed hostile files say the same.
  for (const char* name : {"gltf_buffer_etc_passwd.gltf", "obj_mtllib_etc_passwd.obj"})
    EXPECT_NE(mesh_error(test::repo_path(std::string("tests/engine/data/hostile/") + name)).find("outside its folder"),
              std::string::npos)
        << name;
}

TEST(MeshReferences, OnlyRegularFilesWithinTheSizeLimit) {
  test::ScratchDir dir;
  // A sparse 3 GB buffer: refused from its size, never read.
  {
    std::ofstream(dir.path() / "huge.bin").close();
    std::filesystem::resize_file(dir.path() / "huge.bin", 3ull << 30);
  }
  const std::string why = mesh_error(dir.write("huge.gltf", box_gltf("huge.bin")));
  EXPECT_NE(why.find("more than the 256 MiB"), std::string::npos) << why;
  std::filesystem::create_directories(dir.path() / "folder.bin");
  EXPECT_NE(mesh_error(dir.write("dir.gltf", box_gltf("folder.bin"))).find("not a regular file"), std::string::npos);
  std::filesystem::create_symlink("loop.bin", dir.path() / "loop.bin");
  EXPECT_NE(mesh_error(dir.write("loop.gltf", box_gltf("loop.bin"))).find("cannot be resolved"), std::string::npos);
}

TEST(MeshReferences, FromMemoryReferNoFile) {
  const std::string gltf = box_gltf("/etc/passwd");
  try {
    load_mesh_from_memory(gltf.data(), gltf.size(), "gltf");
    ADD_FAILURE() << "loaded";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("may refer to none"), std::string::npos) << e.what();
  }
}

TEST(MeshReferences, MissingTexturesAreOneWarning) {
  // Ten textures in ../materials, not shipped: one line, not ten.
  const TriMesh m = load_mesh(asset("aws-small-warehouse/ShelfD_01_visual.dae"));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("textures it names not found"), std::string::npos) << m.warnings[0];
}

}  // namespace
}  // namespace wire::engine

namespace wire::engine {
namespace {

// Inputs the fuzzer found (tools/fuzz); each must stay a clean MeshError.
TEST(Mesh, ImporterCrashBecomesAnError) {
  // assimp 5.2's glTF importer dies of SIGSEGV on this text when it is read
  // from memory; from a file it must be a clean error either way.
  EXPECT_THROW(load_mesh(test::repo_path("tests/engine/data/hostile/gltf_importer_segv.gltf")), MeshError);
}

TEST(Mesh, FuzzerFindingsAreCleanErrors) {
  for (const char* name : {"collada_huge_alloc.dae", "obj_map_in_memory_segv.obj"}) {
    try {
      load_mesh(test::repo_path(std::string("tests/engine/data/hostile/") + name));
    } catch (const MeshError& e) {
      SUCCEED() << e.what();
    }
  }
}

}  // namespace
}  // namespace wire::engine
