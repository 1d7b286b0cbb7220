// Files that are complete or absent (docs/robustness.md): every write goes to NAME.part, is
// checked (stream state, size, fsync where a restart depends on it) and renamed; a write that
// fails removes its .part, leaves the previous complete file and throws RunFailure. Input files
// are read only when they are regular files of bounded size. One run per scene and output folder.
#pragma once
#include <cstdint>
#include <string>

namespace granfv {

// Writes text to path through path.part, fsync and a rename; throws RunFailure saying what failed.
void write_file_atomically(const std::string& path, const std::string& text);
// Flushes a written file to the disk (fsync); throws RunFailure when the disk refuses.
void sync_file(const std::string& path);
// Renames a complete temporary into place; throws RunFailure (and removes tmp) when it cannot.
void commit_file(const std::string& tmp, const std::string& path);

// Throws InputError naming path and what unless it is a regular file (after links) of at most
// max_bytes: a directory, a device, a FIFO or an endless file is refused before it is read.
void require_regular_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

// A scene or probe name that becomes part of file names and CSV headers: 1 to 100 characters of
// A-Z a-z 0-9 _ . -, not starting with '.' or '-'. Returns the reason it is not, or "".
std::string invalid_name_reason(const std::string& name);
// Whether file (a bare file name) is one that a run of scene writes: NAME.pvd, NAME.ckpt,
// NAME_NNNN.vtu, NAME_NNNN.pvtu, NAME_NNNN_pR.vtu (a distributed run's pieces), NAME_last_good.vtu,
// NAME_interrupted.vtu, NAME_diagnostics.csv, NAME_probes.csv,
// NAME_loads.csv, NAME_obstacles.csv, NAME_maps.vtu, NAME_summary.csv.
bool is_scene_output(const std::string& file, const std::string& scene);

// Keeps the header and the complete rows with t <= time of a CSV series (first column t): a run
// killed after its checkpoint wrote rows that its restart writes again.
void keep_rows_until(const std::string& csv, double time);

// A CSV series written a whole row at a time: a row the disk refuses in part is cut off again
// (the file keeps only complete rows) and RunFailure is thrown.
class RowFile {
 public:
  RowFile() = default;
  RowFile(const std::string& path, bool append);  // throws RunFailure when it cannot open
  ~RowFile();
  RowFile(RowFile&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_) { o.fd_ = -1; }
  RowFile& operator=(RowFile&& o) noexcept;
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;
  void write(const std::string& rows);
  bool is_open() const { return fd_ >= 0; }

 private:
  std::string path_;
  int fd_ = -1;
};

// An advisory lock (flock) on DIR/SCENE.lock for the lifetime of the object: a second run of the
// same scene into the same folder is refused with InputError; other scenes are not affected. The
// file holds the holder's process id and is removed when the lock is released; one left by a
// killed run is taken over, with a line on stderr naming the process that is gone.
class OutputLock {
 public:
  OutputLock() = default;
  OutputLock(const std::string& dir, const std::string& scene);
  ~OutputLock();
  OutputLock(OutputLock&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_) { o.fd_ = -1; }
  OutputLock& operator=(OutputLock&& o) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  void release();
  std::string path_;
  int fd_ = -1;
};

}  // namespace granfv
