// libFuzzer target: any bytes as a scene file. read_scene_text must either return a scene or
// throw InputError; any other exception, crash or sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.hpp"
#include "io/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    granfv::read_scene_text(text, GRANFV_SOURCE_DIR "/scenes/fuzz.toml");
  } catch (const granfv::InputError&) {
  }
  return 0;
}
