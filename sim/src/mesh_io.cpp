// Triangle meshes from PLY, OBJ and STL files, by Kestrel's own readers
// (mesh_ply.cpp, mesh_obj.cpp, mesh_stl.cpp): the format by the extension,
// the whole file read into memory once (world meshes are a few MB) so that
// the readers check every count against its size and never read past it.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "kestrel/sim/world_io.hpp"
#include "mesh_read.hpp"

namespace kestrel::sim {

MeshSpec load_mesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument("mesh file '" + path + "' does not exist");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".ply" && ext != ".obj" && ext != ".stl")
    throw std::invalid_argument("mesh file '" + path + "': unsupported format '" + ext + "' (use .ply, .obj or .stl)");
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::string bytes(ec ? 0 : size, '\0');
  if (!in || ec || !in.read(bytes.data(), std::streamsize(bytes.size())))
    throw std::invalid_argument("mesh file '" + path + "' cannot be read");
  const mesh::MeshFile f{path, bytes};
  MeshSpec m = ext == ".ply" ? mesh::read_ply(f) : ext == ".obj" ? mesh::read_obj(f) : mesh::read_stl(f);
  if (m.triangles.empty()) mesh::fail(f, "holds no triangles");
  return m;
}

}  // namespace kestrel::sim
