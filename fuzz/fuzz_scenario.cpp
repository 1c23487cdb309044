// The scenario TOML: any text gives a Scenario or an InputError.
#include "demix/io/scenario.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = demix::fuzz::inputFile(".toml", data, size);
  return demix::fuzz::readOrReject([&] { demix::loadScenario(path); });
}
