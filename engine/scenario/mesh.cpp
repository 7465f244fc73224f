#include "engine/scenario/mesh.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>

namespace wire::engine {
namespace {

constexpr uint64_t kMaxMeshFileBytes = 256ull << 20;
constexpr size_t kMaxVertices = 8'000'000;
constexpr size_t kMaxTriangles = 8'000'000;
constexpr int kImportTimeoutSeconds = 60;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool accepted(const std::string& ext) {
  return ext == "obj" || ext == "stl" || ext == "dae" || ext == "gltf" || ext == "glb";
}

// What an import may open. Every file assimp reads (the mesh, a glTF's
// buffers and images, an OBJ's mtllib, ...) must resolve, symlinks
// followed, inside the mesh's own folder, be a regular file, and fit with
// everything opened before it in the 256 MiB a mesh may read: a .gltf of a
// few hundred bytes must not pull in a 3 GB buffer or /etc/passwd. The first
// refusal is kept and fails the import (assimp itself would often just skip
// a file it cannot open).
class SandboxIO : public Assimp::DefaultIOSystem {
 public:
  // An empty `root` allows no file at all (imports from memory).
  explicit SandboxIO(const std::string& root) {
    std::error_code ec;
    if (!root.empty()) root_ = std::filesystem::canonical(root, ec);
    if (ec) root_.clear();
  }
  bool Exists(const char* file) const override { return allowed(file, /*opening=*/false); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!mode || std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+')) {
      refuse(std::string("tries to write '") + (file ? file : "") + "'");
      return nullptr;
    }
    std::filesystem::path real;
    if (!allowed(file, /*opening=*/true, &real)) return nullptr;
    return DefaultIOSystem::Open(real.c_str(), mode);  // what was checked, not what the name points at by now
  }
  const std::string& refusal() const { return refusal_; }

 private:
  bool allowed(const char* file, bool opening, std::filesystem::path* resolved = nullptr) const {
    const std::string name = file ? file : "";
    if (root_.empty()) return refuse("refers to the file '" + name + "' (a mesh read from memory may refer to none)");
    std::error_code ec;
    const std::filesystem::path lexical = std::filesystem::absolute(name, ec).lexically_normal();
    if (std::filesystem::symlink_status(lexical, ec).type() == std::filesystem::file_type::not_found)
      return false;  // absent: nothing is read (assimp says so where it needs the file)
    const std::filesystem::path real = std::filesystem::canonical(lexical, ec);
    if (ec) return refuse("refers to '" + name + "', which cannot be resolved (" + ec.message() + ")");
    const auto [r, p] = std::mismatch(root_.begin(), root_.end(), real.begin(), real.end());
    if (r != root_.end()) return refuse("refers to '" + name + "', outside its folder " + root_.string());
    if (!std::filesystem::is_regular_file(real, ec)) return refuse("refers to '" + name + "', which is not a regular file");
    if (resolved) *resolved = real;
    if (!opening || std::find(counted_.begin(), counted_.end(), real) != counted_.end()) return true;
    const uint64_t size = std::filesystem::file_size(real, ec);
    if (ec) return refuse("cannot read '" + name + "': " + ec.message());
    if (size > kMaxMeshFileBytes - used_)
      return refuse("refers to '" + name + "' (" + std::to_string(size >> 20) + " MiB): with the files before it, more than the " +
                    std::to_string(kMaxMeshFileBytes >> 20) + " MiB a mesh may read");
    used_ += size;  // each file once, however often assimp opens it
    counted_.push_back(real);
    return true;
  }
  bool refuse(const std::string& why) const {
    if (refusal_.empty()) refusal_ = why;
    return false;
  }

  std::filesystem::path root_;
  mutable uint64_t used_ = 0;
  mutable std::vector<std::filesystem::path> counted_;
  mutable std::string refusal_;
};

// An importer that knows only the format the file's extension names, so a
// file is never handed to one of assimp's other parsers because of its content;
// it reads files only through `io` (the importer owns it).
class RestrictedImporter {
 public:
  RestrictedImporter(const std::string& ext, SandboxIO* io) : io_(io) {
    importer_.SetIOHandler(io);
    importer_.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    importer_.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    for (size_t i = importer_.GetImporterCount(); i-- > 0;) {
      const aiImporterDesc* desc = importer_.GetImporterInfo(i);
      std::string exts = desc && desc->mFileExtensions ? desc->mFileExtensions : "";
      bool keep = false;
      size_t start = 0;
      while (start < exts.size()) {
        size_t end = exts.find(' ', start);
        if (end == std::string::npos) end = exts.size();
        keep |= exts.substr(start, end - start) == ext;
        start = end + 1;
      }
      if (!keep) {
        Assimp::BaseImporter* imp = importer_.GetImporter(i);
        if (importer_.UnregisterLoader(imp) == aiReturn_SUCCESS) removed_.emplace_back(imp);
      }
    }
  }
  Assimp::Importer& get() { return importer_; }
  // Throws the sandbox's refusal, if any: an import that tried to read what
  // it may not fails, even where assimp went on without the file.
  void check_io() const {
    if (!io_->refusal().empty()) throw MeshError(io_->refusal());
  }

 private:
  SandboxIO* io_;
  Assimp::Importer importer_;
  std::vector<std::unique_ptr<Assimp::BaseImporter>> removed_;
};

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                  aiProcess_ValidateDataStructure;

TriMesh convert_scene(const aiScene* scene, const std::string& ext, const std::string& dir) {
  TriMesh mesh;
  const bool y_up = ext == "gltf" || ext == "glb";
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const size_t base = mesh.vertices.size();
    if (base + am->mNumVertices > kMaxVertices) throw MeshError("more than 8,000,000 vertices");
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw MeshError("a vertex has a non-finite coordinate");
      mesh.vertices.push_back(y_up ? Vec3{p.x, -p.z, p.y} : Vec3{p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= am->mNumVertices) throw MeshError("a face refers to a missing vertex");
        tri[k] = static_cast<uint32_t>(base + face.mIndices[k]);
      }
      if (mesh.triangles.size() >= kMaxTriangles) throw MeshError("more than 8,000,000 triangles");
      mesh.triangles.push_back(tri);
    }
  }
  if (mesh.triangles.empty()) throw MeshError("the file holds no triangles");
  // Textures are never read (wire draws meshes in flat colours), only looked
  // for, so that one line can say the asset is incomplete.
  std::vector<std::string> missing;
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial* mat = scene->mMaterials[i];
    for (aiTextureType type : {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR, aiTextureType_NORMALS}) {
      for (unsigned t = 0; t < mat->GetTextureCount(type); ++t) {
        aiString tex;
        if (mat->GetTexture(type, t, &tex) != aiReturn_SUCCESS || tex.length == 0 || tex.data[0] == '*') continue;
        std::string name(tex.C_Str());
        if (name.rfind("file://", 0) == 0) name.erase(0, 7);
        std::error_code ec;
        if (!dir.empty() && !std::filesystem::exists(std::filesystem::path(dir) / name, ec)) missing.push_back(name);
      }
    }
  }
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  if (!missing.empty())
    mesh.warnings.push_back(std::to_string(missing.size()) + (missing.size() == 1 ? " texture" : " textures") +
                            " it names not found (first '" + missing[0] +
                            "'); no matter here: wire draws meshes without textures");
  mesh.min = {1e300, 1e300, 1e300};
  mesh.max = {-1e300, -1e300, -1e300};
  for (const Vec3& p : mesh.vertices) {
    mesh.min = {std::min(mesh.min.x, p.x), std::min(mesh.min.y, p.y), std::min(mesh.min.z, p.z)};
    mesh.max = {std::max(mesh.max.x, p.x), std::max(mesh.max.y, p.y), std::max(mesh.max.z, p.z)};
  }
  return mesh;
}

// --- child-process isolation -------------------------------------------------

void put_bytes(std::string& out, const void* p, size_t n) { out.append(static_cast<const char*>(p), n); }
template <class T>
void put(std::string& out, T v) {
  put_bytes(out, &v, sizeof v);
}

std::string serialise(const TriMesh& mesh) {
  std::string out;
  put<uint8_t>(out, 0);
  put<uint64_t>(out, mesh.vertices.size());
  put<uint64_t>(out, mesh.triangles.size());
  put<uint64_t>(out, mesh.warnings.size());
  put_bytes(out, mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  put_bytes(out, mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  for (const std::string& w : mesh.warnings) {
    put<uint64_t>(out, w.size());
    put_bytes(out, w.data(), w.size());
  }
  return out;
}

std::string serialise_error(const std::string& message) {
  std::string out;
  put<uint8_t>(out, 1);
  put<uint64_t>(out, message.size());
  put_bytes(out, message.data(), message.size());
  return out;
}

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  void bytes(void* dst, size_t n) {
    if (n > s_.size() - pos_) throw MeshError("the importer process returned a truncated result");
    std::memcpy(dst, s_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  T get() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  size_t left() const { return s_.size() - pos_; }

 private:
  const std::string& s_;
  size_t pos_ = 0;
};

TriMesh deserialise(const std::string& data) {
  Reader r(data);
  if (r.get<uint8_t>() != 0) {
    const uint64_t n = r.get<uint64_t>();
    if (n > r.left()) throw MeshError("the importer process returned a truncated result");
    std::string msg(n, '\0');
    r.bytes(msg.data(), n);
    throw MeshError(msg);
  }
  const uint64_t nv = r.get<uint64_t>(), nt = r.get<uint64_t>(), nw = r.get<uint64_t>();
  if (nv > kMaxVertices || nt > kMaxTriangles || nw > 1000)
    throw MeshError("the importer process returned an oversized result");
  TriMesh mesh;
  mesh.vertices.resize(nv);
  mesh.triangles.resize(nt);
  r.bytes(mesh.vertices.data(), nv * sizeof(Vec3));
  r.bytes(mesh.triangles.data(), nt * sizeof(mesh.triangles[0]));
  for (uint64_t i = 0; i < nw; ++i) {
    const uint64_t n = r.get<uint64_t>();
    if (n > r.left()) throw MeshError("the importer process returned a truncated result");
    std::string w(n, '\0');
    r.bytes(w.data(), n);
    mesh.warnings.push_back(std::move(w));
  }
  mesh.min = {1e300, 1e300, 1e300};
  mesh.max = {-1e300, -1e300, -1e300};
  for (const Vec3& p : mesh.vertices) {
    mesh.min = {std::min(mesh.min.x, p.x), std::min(mesh.min.y, p.y), std::min(mesh.min.z, p.z)};
    mesh.max = {std::max(mesh.max.x, p.x), std::max(mesh.max.y, p.y), std::max(mesh.max.z, p.z)};
  }
  for (const auto& t : mesh.triangles)
    for (uint32_t i : t)
      if (i >= nv) throw MeshError("the importer process returned a corrupt result");
  return mesh;
}

void write_all(int fd, const std::string& data) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

void check_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MeshError("file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw MeshError("not a regular file");
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throw MeshError("cannot read the file: " + ec.message());
  if (size == 0) throw MeshError("the file is empty");
  if (size > kMaxMeshFileBytes) throw MeshError("the file is larger than 256 MiB");
  if (!accepted(lower_extension(path)))
    throw MeshError("unsupported mesh format '." + lower_extension(path) + "' (accepted: obj, stl, dae, gltf, glb)");
}

}  // namespace

bool is_supported_mesh_extension(const std::string& path) { return accepted(lower_extension(path)); }

TriMesh load_mesh_in_process(const std::string& path) {
  check_file(path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  RestrictedImporter imp(lower_extension(path), new SandboxIO(dir.empty() ? "." : dir.string()));
  const aiScene* scene = imp.get().ReadFile(path, kImportFlags);
  imp.check_io();
  if (!scene) {
    std::string why = imp.get().GetErrorString();
    if (why.find("No suitable reader") != std::string::npos) why = "not a valid ." + lower_extension(path) + " file";
    throw MeshError("cannot be read" + (why.empty() ? std::string() : ": " + why));
  }
  return convert_scene(scene, lower_extension(path), dir.string());
}

TriMesh load_mesh_from_memory(const void* data, size_t size, const std::string& extension) {
  std::string ext = lower_extension("x." + extension);
  if (!accepted(ext)) throw MeshError("unsupported mesh format '." + extension + "'");
  if (size == 0) throw MeshError("the buffer is empty");
  RestrictedImporter imp(ext, new SandboxIO(""));
  const aiScene* scene = imp.get().ReadFileFromMemory(data, size, kImportFlags, ext.c_str());
  imp.check_io();
  if (!scene) throw MeshError(std::string("cannot be read: ") + imp.get().GetErrorString());
  return convert_scene(scene, ext, "");
}

// A sanitizer's shadow memory is address space: under a cap on it the child
// cannot map anything. GCC says so with __SANITIZE_*__, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define WIRE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define WIRE_SANITIZED 1
#endif
#endif
#ifndef WIRE_SANITIZED
#define WIRE_SANITIZED 0
#endif

TriMesh load_mesh(const std::string& path) {
  check_file(path);
  int fds[2];
  if (::pipe(fds) != 0) return load_mesh_in_process(path);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return load_mesh_in_process(path);
  }
  if (pid == 0) {
    ::close(fds[0]);
    rlimit cpu{kImportTimeoutSeconds, kImportTimeoutSeconds + 5};
    ::setrlimit(RLIMIT_CPU, &cpu);
#if !WIRE_SANITIZED
    rlimit mem{4ull << 30, 4ull << 30};  // a hostile count must not take the machine
    ::setrlimit(RLIMIT_AS, &mem);
#endif
    std::string out;
    try {
      out = serialise(load_mesh_in_process(path));
    } catch (const std::exception& e) {
      out = serialise_error(e.what());
    } catch (...) {
      out = serialise_error("cannot be read");
    }
    write_all(fds[1], out);
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string data;
  char buf[1 << 16];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kImportTimeoutSeconds);
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int pr = ::poll(&pfd, 1, static_cast<int>(left.count()));
    if (pr < 0 && errno == EINTR) continue;
    if (pr <= 0) {
      timed_out = pr == 0;
      break;
    }
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) throw MeshError("the importer took longer than 60 s on this file and was stopped");
  if (WIFSIGNALED(status))
    throw MeshError("the importer crashed on this file (signal " + std::to_string(WTERMSIG(status)) + ")");
  if (data.empty()) throw MeshError("the importer process returned nothing");
  return deserialise(data);
}

std::string assimp_version() {
  return std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
         std::to_string(aiGetVersionPatch());
}

}  // namespace wire::engine
