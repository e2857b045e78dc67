// World YAML (sim/src/world_io.cpp): the documented rejection is a
// WorldFileError naming the file; anything else escaping is a finding. A
// world's mesh may name tri.obj, a valid triangle in the scratch folder.
#include "fuzz_input.hpp"
#include "kestrel/sim/world_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kestrel::fuzz::write_scratch("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    kestrel::sim::parse_world_spec(text, "fuzz_world.yaml", kestrel::fuzz::scratch_dir());
  } catch (const kestrel::sim::WorldFileError& e) {
    kestrel::fuzz::require_clear(e, "fuzz_world.yaml");
  }
  return 0;
}
