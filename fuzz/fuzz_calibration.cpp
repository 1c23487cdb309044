// A calibration file, as material.calibration reads it over a scenario's
// material with the concrete law (so that the strengths are read too).
#include "demix/io/scenario.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = demix::fuzz::inputFile(".toml", data, size);
  return demix::fuzz::readOrReject([&] {
    demix::MaterialSection m;
    m.tensileStrength = 3e6;
    m.cohesion = 6e6;
    m.softening = 5;
    demix::readCalibration(path, m);
  });
}
