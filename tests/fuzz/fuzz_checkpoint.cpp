// libFuzzer target: bytes as the body of a checkpoint, with a valid checksum appended (random
// bytes would otherwise never pass the checksum, and the parser behind it would go untested).
// parse_checkpoint must either return a checkpoint or throw InputError.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "common/error.hpp"
#include "io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<char> bytes = {'G', 'R', 'A', 'N', 'F', 'V', 'C', '1'};
  bytes.insert(bytes.end(), data, data + size);
  granfv::Hasher sum;
  sum.bytes(bytes.data(), bytes.size());
  const std::uint64_t value = sum.value();
  const char* v = reinterpret_cast<const char*>(&value);
  bytes.insert(bytes.end(), v, v + sizeof value);
  try {
    granfv::parse_checkpoint(std::move(bytes), "fuzz.ckpt");
  } catch (const granfv::InputError&) {
  }
  return 0;
}
