// Checkpoints: the complete state of a run in one binary file, with the scene's hash (so a
// checkpoint from another scene is refused) and a checksum (so a corrupt one is refused).
// Written to a temporary name and renamed. A restarted run continues bitwise identically.
// Format GRANFVC4 (little-endian; GRANFVC3's layout, with the scene hash that takes each model's
// declared keys, models/scene_keys.hpp): the header (magic, the counters of Checkpoint), then per
// cell of the whole mesh in its order a record of n_cons + n_peaks doubles (the conserved state,
// then the running peaks: app/run_parts.hpp), then the output list, then the FNV-1a sum of all
// the bytes before it. Cell records let a distributed run stream the cells through its root a
// window at a time, in both directions (docs/distributed.md): no copy of the whole state.
#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace granfv {

// FNV-1a, 64 bit: for scene hashes and checksums.
class Hasher {
 public:
  void bytes(const void* data, std::size_t n);
  void number(double v) { bytes(&v, sizeof v); }
  void integer(std::int64_t v) { bytes(&v, sizeof v); }
  void text(const std::string& s) { integer(static_cast<std::int64_t>(s.size())); bytes(s.data(), s.size()); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

// What a checkpoint holds besides its cells.
struct Checkpoint {
  std::uint64_t scene_hash = 0;
  std::uint64_t n_cells = 0, n_cons = 0, n_peaks = 0;
  double time = 0.0, boundary_outflow = 0.0;
  std::int64_t steps = 0, cell_steps = 0;
  std::int64_t next_output = 0, outputs_written = 0;
  std::vector<std::pair<double, std::string>> pvd;  // the outputs written so far
  std::size_t width() const { return n_cons + n_peaks; }  // doubles per cell
};

// Writes path.part: the header at construction, the cells in order (cell), the output list and
// the sum at finish, which renames it to path. A write error is reported by finish (RunFailure),
// never by cell: a distributed root keeps taking part in the gathers that bring the cells.
// Destroyed unfinished, it removes path.part.
class CheckpointWriter {
 public:
  CheckpointWriter(std::string path, const Checkpoint& head);
  ~CheckpointWriter();
  // the next cell's state (n_cons) and peaks (n_peaks)
  void cell(const double* state, const double* peaks);
  void finish(const std::vector<std::pair<double, std::string>>& pvd);

 private:
  void raw(const void* p, std::size_t n);
  void flush();
  std::string path_, tmp_;
  std::size_t n_cons_, n_peaks_;
  std::ofstream file_;
  Hasher sum_;
  std::vector<char> buffer_;
  bool finished_ = false;
};

// Reads a checkpoint: the constructor checks the header, the sizes, the output list's names and
// the checksum (one pass over the file, a chunk at a time) and throws InputError naming the file
// for an unreadable, truncated or corrupt one; the cells are then read a range at a time.
class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path);
  // the same from the file's bytes (path names it in messages)
  CheckpointReader(std::vector<char> bytes, const std::string& path);
  ~CheckpointReader();
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;
  const Checkpoint& head() const { return head_; }
  // the records of cells first .. first + count, width() doubles each, into out
  void cells(std::uint64_t first, std::uint64_t count, double* out) const;

 private:
  void open();
  void read_at(std::uint64_t offset, std::size_t n, void* out) const;
  std::string path_;
  std::vector<char> bytes_;  // from memory, or
  int fd_ = -1;              // from the file
  std::uint64_t size_ = 0;
  Checkpoint head_;
};

}  // namespace granfv
