// Mesh files through Kestrel's readers (load_mesh, sim/src/mesh_*.cpp). The
// format comes from the content, as the extension would for a real file:
// "ply" first is PLY, "solid" or bytes that are no text is STL (ASCII or
// binary), else OBJ.
#include <algorithm>

#include "fuzz_input.hpp"
#include "kestrel/sim/world_io.hpp"

namespace {
const char* extension_for(std::string_view b) {
  if (b.substr(0, 3) == "ply") return ".ply";
  if (b.substr(0, 5) == "solid") return ".stl";
  const bool text = std::all_of(b.begin(), b.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == '\n' || u == '\r' || u == '\t' || (u >= 32 && u < 127);
  });
  return text ? ".obj" : ".stl";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = kestrel::fuzz::write_scratch(std::string("mesh") + extension_for(bytes), bytes);
  try {
    kestrel::sim::load_mesh(path);
  } catch (const std::invalid_argument& e) {
    kestrel::fuzz::require_clear(e, path);
  }
  return 0;
}
