#include "common/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace granfv {

namespace {

std::string os_error(int err) { return std::strerror(err); }

// Writes all of text to fd (retrying interrupted and short writes); 0 or the errno that stopped it.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

void remove_quietly(const std::string& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

}  // namespace

void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw RunFailure("cannot reopen " + path + " to flush it to disk: " + os_error(errno));
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  if (rc != 0) throw RunFailure("cannot flush " + path + " to disk: " + os_error(err));
}

void commit_file(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw RunFailure("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".part";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RunFailure("cannot write " + tmp + ": " + os_error(errno));
  int err = write_all(fd, text);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    remove_quietly(tmp);
    throw RunFailure("cannot write " + tmp + ": " + os_error(err) + " (the previous " + path + " is kept)");
  }
  commit_file(tmp, path);
}

void require_regular_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, "", "cannot open the file (expected " + what + ")");
  if (std::filesystem::is_directory(status)) throw InputError(path, "", "is a directory, expected " + what);
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path, "", "is not a regular file (a device, FIFO or socket?), expected " + what);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "", "cannot read its size: " + ec.message());
  if (size > max_bytes) {
    std::ostringstream s;
    s << "is " << size << " bytes, more than the " << max_bytes << " bytes allowed for " << what;
    throw InputError(path, "", s.str());
  }
}

std::string invalid_name_reason(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > 100) return "is longer than 100 characters";
  if (name[0] == '.' || name[0] == '-') return "starts with '" + std::string(1, name[0]) + "'";
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
    if (!ok) {
      std::ostringstream s;
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) s << "holds the byte 0x" << std::hex << (static_cast<unsigned>(c) & 0xff);
      else s << "holds the character '" << c << "'";
      return s.str();
    }
  }
  return "";
}

bool is_scene_output(const std::string& f, const std::string& scene) {
  for (const char* suffix : {".pvd", ".ckpt", "_last_good.vtu", "_interrupted.vtu", "_diagnostics.csv", "_probes.csv", "_loads.csv",
                            "_obstacles.csv", "_maps.vtu", "_summary.csv"})
    if (f == scene + suffix) return true;
  // NAME_NNNN.vtu, NAME_NNNN.pvtu and a distributed run's pieces NAME_NNNN_pR.vtu: four or more
  // digits N, one or more R
  auto digits = [](const std::string& d, std::size_t at_least) {
    return d.size() >= at_least && std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (f.size() < scene.size() + 2 || f.compare(0, scene.size() + 1, scene + "_") != 0) return false;
  std::string rest = f.substr(scene.size() + 1);
  if (rest.ends_with(".pvtu")) return digits(rest.substr(0, rest.size() - 5), 4);
  if (!rest.ends_with(".vtu")) return false;
  rest.resize(rest.size() - 4);
  const std::size_t piece = rest.find("_p");
  if (piece == std::string::npos) return digits(rest, 4);
  return digits(rest.substr(0, piece), 4) && digits(rest.substr(piece + 2), 1);
}

void keep_rows_until(const std::string& csv, double time) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) return;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string kept;
  std::size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // an incomplete last row
    const std::string row = text.substr(pos, end + 1 - pos);
    pos = end + 1;
    if (header) {
      kept += row;
      header = false;
      continue;
    }
    char* after = nullptr;
    const double t = std::strtod(row.c_str(), &after);
    if (after != row.c_str() && *after == ',' && t <= time + 1e-9 * std::max(1.0, std::abs(time))) kept += row;
  }
  if (kept != text) write_file_atomically(csv, kept);
}

RowFile::RowFile(const std::string& path, bool append) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (fd_ < 0) throw RunFailure("cannot open " + path + " for writing: " + os_error(errno));
}

RowFile::~RowFile() {
  if (fd_ >= 0) ::close(fd_);
}

RowFile& RowFile::operator=(RowFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void RowFile::write(const std::string& rows) {
  const off_t start = ::lseek(fd_, 0, SEEK_END);
  if (const int err = write_all(fd_, rows); err != 0) {
    if (start >= 0 && ::ftruncate(fd_, start) != 0) {  // the partial row out again; nothing more to do if not
    }
    throw RunFailure("cannot write " + path_ + ": " + os_error(err) + " (its complete rows are kept)");
  }
}

OutputLock::OutputLock(const std::string& dir, const std::string& scene) {
  const std::string path = (std::filesystem::path(dir) / (scene + ".lock")).string();
  // A released lock's file is removed: a process that opened it just before and locks it after
  // holds a file no longer at the path, so it checks that its file is the path's and else tries
  // again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(path, "", "cannot create the run's lock file: " + os_error(errno));
    const int locked = ::flock(fd_, LOCK_EX | LOCK_NB), err = errno;
    if (locked != 0 && err != EWOULDBLOCK) {  // a file system without locks (some network ones): run unlocked
      ::close(fd_);
      fd_ = -1;
      return;
    }
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    if (locked != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(dir, "", "another granfv run of scene " + scene + " (process " + (holder.empty() ? "?" : holder) +
                                    ") is writing into this folder; wait for it to end or give another --out");
    }
    struct stat held {}, named {};
    if (::fstat(fd_, &held) != 0 || ::stat(path.c_str(), &named) != 0 || held.st_ino != named.st_ino ||
        held.st_dev != named.st_dev) {
      ::close(fd_);  // the file was removed (released) between the open and the lock
      fd_ = -1;
      continue;
    }
    path_ = path;
    if (!holder.empty())  // a killed run's lock: its process is gone, or it would hold the lock
      std::fprintf(stderr, "granfv: taking over %s, left by process %s, which has ended\n", path.c_str(), holder.c_str());
    const std::string me = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) == 0) {
      const ssize_t ignored = ::pwrite(fd_, me.data(), me.size(), 0);
      (void)ignored;
    }
    return;
  }
  throw InputError(path, "", "cannot take the run's lock: its file keeps being replaced");
}

void OutputLock::release() {
  if (fd_ < 0) return;
  if (!path_.empty()) ::unlink(path_.c_str());  // while still held: no one else holds this file
  ::close(fd_);
  fd_ = -1;
}

OutputLock::~OutputLock() { release(); }

OutputLock& OutputLock::operator=(OutputLock&& o) noexcept {
  if (this != &o) {
    release();
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

}  // namespace granfv
