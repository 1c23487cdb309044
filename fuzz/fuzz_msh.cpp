// A user's Gmsh mesh (.msh): any bytes give a checked TetMesh or an InputError.
#include "demix/mesh/gmsh_mesher.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = demix::fuzz::inputFile(".msh", data, size);
  return demix::fuzz::readOrReject([&] { demix::readGmshFile(path); });
}
