#include "mesh/mesh_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "mesh/geo_guard.hpp"

namespace granfv {
namespace {

std::string worker_executable;
MeshLimits limits_now;

constexpr char raw_magic[8] = {'G', 'R', 'A', 'N', 'F', 'V', 'R', '1'};

std::string read_text(const std::string& path, std::size_t max_bytes) {
  std::ifstream f(path, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (s.size() > max_bytes) s.resize(max_bytes);
  return s;
}

// a number as text that reads back to the same double
std::string exact_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

void use_mesh_worker(const std::string& executable) { worker_executable = executable; }
const std::string& mesh_worker() { return worker_executable; }
void set_mesh_limits(const MeshLimits& limits) { limits_now = limits; }
const MeshLimits& mesh_limits() { return limits_now; }

namespace {

// The folders of granfv processes that were killed (their `owner` names a process that has
// ended; without one, an hour old): removed, this user's only.
void clear_dead_folders(const std::string& base) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(base, ec)) {
    const std::string name = entry.path().filename().string();
    struct stat st {};
    if (!name.starts_with("granfv-mesh-") || ::lstat(entry.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode) ||
        st.st_uid != ::getuid())
      continue;
    std::ifstream owner(entry.path() / "owner");
    long pid = 0;
    const bool dead = (owner >> pid) ? pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH
                                     : std::time(nullptr) - st.st_mtime > 3600;
    if (dead) std::filesystem::remove_all(entry.path(), ec);
  }
}

}  // namespace

TempDirectory::TempDirectory() {
  const char* base_env = std::getenv("TMPDIR");
  const std::string base = base_env && *base_env ? base_env : "/tmp";
  clear_dead_folders(base);
  std::string pattern = base + "/granfv-mesh-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw InputError(pattern, "", std::string("cannot create a temporary directory: ") + std::strerror(errno));
  path_ = buf.data();
  std::ofstream(path_ + "/owner") << ::getpid() << "\n";  // for clear_dead_folders of a later process
}

TempDirectory::~TempDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_raw_mesh(const std::string& path, const RawMesh& raw) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  auto put = [&](const void* p, std::size_t n) {
    if (n > 0) f.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
  };
  auto count = [&](std::size_t n) {
    const std::uint64_t v = n;
    put(&v, sizeof v);
  };
  put(raw_magic, sizeof raw_magic);
  count(raw.nodes.size()), put(raw.nodes.data(), raw.nodes.size() * sizeof raw.nodes[0]);
  count(raw.triangles.size()), put(raw.triangles.data(), raw.triangles.size() * sizeof raw.triangles[0]);
  count(raw.boundary_edges.size()), put(raw.boundary_edges.data(), raw.boundary_edges.size() * sizeof raw.boundary_edges[0]);
  count(raw.boundary_names.size());
  for (const auto& n : raw.boundary_names) count(n.size()), put(n.data(), n.size());
  count(raw.triangle_region.size()), put(raw.triangle_region.data(), raw.triangle_region.size() * sizeof(int));
  count(raw.region_names.size());
  for (const auto& n : raw.region_names) count(n.size()), put(n.data(), n.size());
  f.close();
  if (!f) throw InputError(path, "", "cannot write the mesh worker's result");
}

RawMesh read_raw_mesh(const std::string& path, const std::string& source) {
  std::ifstream f(path, std::ios::binary);
  return parse_raw_mesh(std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>()), source);
}

RawMesh parse_raw_mesh(const std::string& data, const std::string& source) {
  std::size_t pos = 0;
  auto get = [&](void* p, std::size_t n) {
    if (n == 0) return;
    if (n > data.size() - pos) throw InputError(source, "", "the mesh worker's result is truncated");
    std::memcpy(p, data.data() + pos, n);
    pos += n;
  };
  auto count = [&](std::size_t item) {
    std::uint64_t v;
    get(&v, sizeof v);
    if (v > (data.size() - pos) / item) throw InputError(source, "", "the mesh worker's result is truncated");
    return static_cast<std::size_t>(v);
  };
  char m[8];
  get(m, 8);
  if (std::memcmp(m, raw_magic, 8) != 0) throw InputError(source, "", "the mesh worker's result is not a mesh");
  RawMesh raw;
  raw.source = source;
  raw.nodes.resize(count(sizeof raw.nodes[0])), get(raw.nodes.data(), raw.nodes.size() * sizeof raw.nodes[0]);
  raw.triangles.resize(count(sizeof raw.triangles[0])), get(raw.triangles.data(), raw.triangles.size() * sizeof raw.triangles[0]);
  raw.boundary_edges.resize(count(sizeof raw.boundary_edges[0]));
  get(raw.boundary_edges.data(), raw.boundary_edges.size() * sizeof raw.boundary_edges[0]);
  raw.boundary_names.resize(count(8));
  for (auto& n : raw.boundary_names) {
    n.resize(count(1));
    get(n.data(), n.size());
  }
  raw.triangle_region.resize(count(sizeof(int))), get(raw.triangle_region.data(), raw.triangle_region.size() * sizeof(int));
  raw.region_names.resize(count(8));
  for (auto& n : raw.region_names) {
    n.resize(count(1));
    get(n.data(), n.size());
  }
  return raw;
}

namespace {

// The InputError of a mesh worker that ended without a mesh: its own message where it gave one
// (exit code 2), else its signal or exit code with gmsh's error lines from its log
[[noreturn]] void throw_worker_failure(const std::string& geo, int status, const std::string& log) {
  std::string message = read_text(log, 4000);
  const std::string prefix = "granfv: error: ";
  const std::size_t at = message.rfind(prefix);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 2 && at != std::string::npos) {
    message = message.substr(at + prefix.size());
    while (!message.empty() && message.back() == '\n') message.pop_back();
    throw InputError(message);
  }
  std::ostringstream s;
  if (WIFSIGNALED(status)) s << "gmsh died with signal " << WTERMSIG(status) << " (" << ::strsignal(WTERMSIG(status)) << ") while meshing it";
  else s << "the mesh worker failed with exit code " << WEXITSTATUS(status);
  // gmsh's own error lines say why (an error inside gmsh's threads aborts it)
  std::istringstream lines(message);
  std::string line, errors;
  while (std::getline(lines, line))
    if (line.rfind("Error", 0) == 0) errors += (errors.empty() ? "" : "; ") + line.substr(line.find(':') == std::string::npos ? 0 : line.find(':') + 2);
  if (!errors.empty()) s << ": gmsh says: " << errors;
  else if (!message.empty()) s << ": " << message.substr(0, 500);
  throw InputError(geo, "", s.str());
}

}  // namespace

RawMesh mesh_geo_in_child(const std::string& geo, const GeoParameters& parameters, const std::string& msh_tmp,
                          double msh_version) {
  const TempDirectory tmp;
  const std::string result = tmp.file("mesh.raw"), log = tmp.file("stderr");
  std::vector<std::string> args = {worker_executable, "mesh-worker", geo, result, "--max-triangles",
                                   std::to_string(limits_now.max_triangles)};
  if (!msh_tmp.empty()) args.insert(args.end(), {"--msh", msh_tmp, "--msh-version", exact_text(msh_version)});
  for (const auto& [name, value] : parameters) args.insert(args.end(), {"--setnumber", name, exact_text(value)});
  if (geo_trusted()) args.push_back("--trust-geo");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // memory: three quarters of the machine (gmsh then fails with bad_alloc, reported by the child)
  const double memory = 0.75 * static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError(geo, "", std::string("cannot start the mesh worker: ") + std::strerror(errno));
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    ::setpgid(0, 0);  // its own group: a program it starts (--trust-geo) goes with it
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // and it dies with granfv, even a granfv killed with SIGKILL
    if (::getppid() != parent) ::_exit(127);
    restore_signal_mask();
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) ::dup2(fd, STDERR_FILENO), ::dup2(fd, STDOUT_FILENO);
#if !defined(__SANITIZE_ADDRESS__)
    if (memory > 0) {
      struct rlimit lim;
      lim.rlim_cur = lim.rlim_max = static_cast<rlim_t>(memory);
      ::setrlimit(RLIMIT_AS, &lim);
    }
#endif
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) throw InputError(geo, "", std::string("lost the mesh worker: ") + std::strerror(errno));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool stop = stop_requested() != 0, late = elapsed > limits_now.seconds;
    if (stop || late) {
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (stop) throw Interrupted("interrupted while meshing " + geo + "; nothing written");
      std::ostringstream s;
      s << "meshing took longer than the limit of " << limits_now.seconds
        << " s (--mesh-time-limit): a mesh size far too small for the domain, or an endless loop in the .geo?";
      throw InputError(geo, "", s.str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(elapsed < 1 ? 2 : 20));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    if (!std::filesystem::exists(result))
      throw InputError(geo, "", "gmsh ended without a mesh (an Exit in the .geo?)");
    return read_raw_mesh(result, geo);
  }
  throw_worker_failure(geo, status, log);
}

}  // namespace granfv
