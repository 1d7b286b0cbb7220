#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "common/error.hpp"
#include "common/files.hpp"

namespace granfv {

void Hasher::bytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= p[i];
    h_ *= 1099511628211ull;
  }
}

namespace {

constexpr char magic[8] = {'G', 'R', 'A', 'N', 'F', 'V', 'C', '4'};
constexpr std::uint64_t header_bytes = sizeof magic + 10 * 8;
constexpr std::size_t chunk_bytes = 1 << 20;

}  // namespace

CheckpointWriter::CheckpointWriter(std::string path, const Checkpoint& head)
    : path_(std::move(path)), tmp_(path_ + ".part"), n_cons_(head.n_cons), n_peaks_(head.n_peaks) {
  file_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!file_) throw RunFailure("cannot write the checkpoint " + tmp_ + ": " + std::strerror(errno));
  buffer_.reserve(chunk_bytes + 256);
  raw(magic, sizeof magic);
  for (const std::uint64_t v : {head.scene_hash, head.n_cells, head.n_cons, head.n_peaks}) raw(&v, sizeof v);
  raw(&head.time, 8), raw(&head.boundary_outflow, 8);
  for (const std::int64_t v : {head.steps, head.cell_steps, head.next_output, head.outputs_written}) raw(&v, sizeof v);
  // fault injection for the tests (tests/mpi/test_mpi.sh, docs/robustness.md): with
  // GRANFV_FAULT_CHECKPOINT_PAUSE=S every checkpoint write waits S seconds with its .part open,
  // so that a test can kill a process in the middle of one
  if (const char* pause = std::getenv("GRANFV_FAULT_CHECKPOINT_PAUSE"))
    std::this_thread::sleep_for(std::chrono::duration<double>(std::strtod(pause, nullptr)));
}

CheckpointWriter::~CheckpointWriter() {
  if (finished_) return;
  file_.close();
  std::error_code ignored;
  std::filesystem::remove(tmp_, ignored);
}

void CheckpointWriter::raw(const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  buffer_.insert(buffer_.end(), c, c + n);
  if (buffer_.size() >= chunk_bytes) flush();
}

void CheckpointWriter::flush() {
  sum_.bytes(buffer_.data(), buffer_.size());
  file_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

void CheckpointWriter::cell(const double* state, const double* peaks) {
  raw(state, n_cons_ * sizeof(double));
  raw(peaks, n_peaks_ * sizeof(double));
}

void CheckpointWriter::finish(const std::vector<std::pair<double, std::string>>& pvd) {
  const std::uint64_t entries = pvd.size();
  raw(&entries, sizeof entries);
  for (const auto& [t, name] : pvd) {
    const std::uint64_t length = name.size();
    raw(&t, sizeof t), raw(&length, sizeof length), raw(name.data(), name.size());
  }
  flush();
  const std::uint64_t sum = sum_.value();
  file_.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  file_.close();
  if (!file_) {
    const int err = errno;
    throw RunFailure("cannot write the checkpoint " + tmp_ + ": " + (err ? std::strerror(err) : "write error"));
  }
  sync_file(tmp_);
  commit_file(tmp_, path_);
  finished_ = true;
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  require_regular_file(path, std::uintmax_t{1} << 40, "a granfv checkpoint");
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, "", std::string("cannot open the checkpoint: ") + std::strerror(errno));
  size_ = std::filesystem::file_size(path);
  open();
}

CheckpointReader::CheckpointReader(std::vector<char> bytes, const std::string& path)
    : path_(path), bytes_(std::move(bytes)), size_(bytes_.size()) {
  open();
}

CheckpointReader::~CheckpointReader() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointReader::read_at(std::uint64_t offset, std::size_t n, void* out) const {
  if (offset > size_ || n > size_ - offset) throw InputError(path_, "", "truncated checkpoint (expected more data)");
  if (fd_ < 0) {
    std::memcpy(out, bytes_.data() + offset, n);
    return;
  }
  char* at = static_cast<char*>(out);
  while (n > 0) {
    const ssize_t got = ::pread(fd_, at, n, static_cast<off_t>(offset));
    if (got <= 0) {
      if (got < 0 && errno == EINTR) continue;
      throw InputError(path_, "", got < 0 ? std::string("cannot read the checkpoint: ") + std::strerror(errno)
                                          : std::string("truncated checkpoint (expected more data)"));
    }
    at += got, offset += static_cast<std::uint64_t>(got), n -= static_cast<std::size_t>(got);
  }
}

void CheckpointReader::open() {
  char m[8] = {};
  if (size_ < header_bytes + 16) {
    if (size_ >= sizeof m) read_at(0, sizeof m, m);
    if (std::memcmp(m, magic, 7) != 0) throw InputError(path_, "", "not a granfv checkpoint (expected the header GRANFVC4)");
    throw InputError(path_, "", "truncated checkpoint (expected more data)");
  }
  read_at(0, sizeof m, m);
  if (std::memcmp(m, magic, sizeof magic) != 0)
    throw InputError(path_, "", std::memcmp(m, magic, 7) == 0 ? "a checkpoint of an older granfv (header " + std::string(m, 8) +
                                                                    "; this one reads GRANFVC4): rerun from the start"
                                                              : "not a granfv checkpoint (expected the header GRANFVC4)");
  // the sum of every byte before the last 8, a chunk at a time
  std::uint64_t stored = 0;
  read_at(size_ - 8, 8, &stored);
  Hasher sum;
  std::vector<char> chunk(static_cast<std::size_t>(std::min<std::uint64_t>(chunk_bytes, size_ - 8)));
  for (std::uint64_t at = 0; at < size_ - 8; at += chunk.size()) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(chunk.size(), size_ - 8 - at));
    read_at(at, n, chunk.data());
    sum.bytes(chunk.data(), n);
  }
  if (sum.value() != stored) throw InputError(path_, "", "corrupt checkpoint: the checksum does not match");
  std::uint64_t counts[4];
  read_at(sizeof magic, sizeof counts, counts);
  head_.scene_hash = counts[0], head_.n_cells = counts[1], head_.n_cons = counts[2], head_.n_peaks = counts[3];
  double reals[2];
  read_at(sizeof magic + 32, sizeof reals, reals);
  head_.time = reals[0], head_.boundary_outflow = reals[1];
  std::int64_t counters[4];
  read_at(sizeof magic + 48, sizeof counters, counters);
  head_.steps = counters[0], head_.cell_steps = counters[1], head_.next_output = counters[2], head_.outputs_written = counters[3];
  const std::uint64_t body = size_ - header_bytes - 16;  // the cells' and the output list's bytes
  if (head_.n_cons == 0 || head_.n_cons > 16 || head_.n_peaks > 16 || head_.n_cells == 0 ||
      head_.n_cells > body / (8 * head_.width()))
    throw InputError(path_, "", "corrupt checkpoint: its cell or component count is out of range");
  // the output list, after the cells, up to the sum
  std::uint64_t at = header_bytes + head_.n_cells * 8 * head_.width(), entries = 0;
  read_at(at, 8, &entries);
  at += 8;
  if (entries > (size_ - 8 - at) / 16) throw InputError(path_, "", "corrupt checkpoint: its output list is longer than the file");
  for (std::uint64_t i = 0; i < entries; ++i) {
    double t = 0;
    std::uint64_t length = 0;
    read_at(at, 8, &t), read_at(at + 8, 8, &length);
    at += 16;
    if (length > 4096 || length > size_ - 8 - at) throw InputError(path_, "", "corrupt checkpoint: an output file name is too long");
    std::string name(length, '\0');
    read_at(at, length, name.data());
    at += length;
    if (!invalid_name_reason(name).empty()) throw InputError(path_, "", "corrupt checkpoint: an output file name is not a plain file name");
    head_.pvd.emplace_back(t, name);
  }
  if (at != size_ - 8) throw InputError(path_, "", "corrupt checkpoint: bytes after its output list");
}

void CheckpointReader::cells(std::uint64_t first, std::uint64_t count, double* out) const {
  if (first > head_.n_cells || count > head_.n_cells - first) throw std::logic_error("CheckpointReader::cells: out of range");
  read_at(header_bytes + first * 8 * head_.width(), static_cast<std::size_t>(count * 8 * head_.width()), out);
}

}  // namespace granfv
