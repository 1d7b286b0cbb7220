// libFuzzer target: bytes as the body of a checkpoint, with a valid checksum appended (random
// bytes would otherwise never pass the checksum, and the parser behind it would go untested).
// The reader must either read the checkpoint and every cell or throw InputError.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "common/error.hpp"
#include "io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<char> bytes = {'G', 'R', 'A', 'N', 'F', 'V', 'C', '3'};
  bytes.insert(bytes.end(), data, data + size);
  granfv::Hasher sum;
  sum.bytes(bytes.data(), bytes.size());
  const std::uint64_t value = sum.value();
  const char* v = reinterpret_cast<const char*>(&value);
  bytes.insert(bytes.end(), v, v + sizeof value);
  try {
    const granfv::CheckpointReader reader(std::move(bytes), "fuzz.ckpt");
    std::vector<double> cells(reader.head().width());
    for (std::uint64_t c = 0; c < reader.head().n_cells; ++c) reader.cells(c, 1, cells.data());
  } catch (const granfv::InputError&) {
  }
  return 0;
}
