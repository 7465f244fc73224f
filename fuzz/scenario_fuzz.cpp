// Any bytes as a scenario file: parsing and deriving G' either succeed or throw
// InputError; anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wire::engine::Scenario s = wire::engine::parse_scenario(text, "fuzz.yaml");
    (void)wire::engine::derive_layout(s);
  } catch (const wire::engine::InputError&) {
  }
  return 0;
}
