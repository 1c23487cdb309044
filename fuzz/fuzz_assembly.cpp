// The .dea assembly file: any bytes give an Assembly or an InputError.
#include "demix/io/assembly_file.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = demix::fuzz::inputFile(".dea", data, size);
  return demix::fuzz::readOrReject([&] { demix::loadAssembly(path); });
}
