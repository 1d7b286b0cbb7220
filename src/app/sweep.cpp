#include "app/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/interrupt.hpp"
#include "io/scene.hpp"

namespace granfv {

namespace {

namespace fs = std::filesystem;

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The run's parameters as its folder records them: one KEY=VALUE a line.
std::string parameter_text(const std::vector<SceneOverride>& set) {
  std::string t;
  for (const auto& o : set) t += o.key + "=" + o.value + "\n";
  return t;
}

// Starts args[0] with args, its output to the file log (and, threads > 0, OMP_NUM_THREADS set for
// it and its own children: the run's mesh worker; input >= 0, its standard input from that
// descriptor); returns the child's pid.
pid_t spawn(std::vector<std::string> args, const std::string& log, int threads = 0, int input = -1) {
  const pid_t pid = fork();
  if (pid < 0) throw RunFailure("cannot start " + args[0] + " (fork failed)");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    if (input >= 0) dup2(input, 0);
    if (threads > 0) setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    restore_signal_mask();
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Starts `granfv run` of one combination, its output to run_dir/log.txt.
pid_t start_run(const SweepOptions& opt, const std::vector<SceneOverride>& set, const fs::path& run_dir) {
  std::vector<std::string> args = {opt.executable, "run", opt.scene, "--out", run_dir.string(), "--quiet", "--threads",
                                   std::to_string(opt.threads)};
  for (const auto& o : set) args.push_back("--set"), args.push_back(o.key + "=" + o.value);
  return spawn(std::move(args), (run_dir / "log.txt").string(), opt.threads);
}

// The sweep's chart (tools/sweep_chart.py, Debian's python3-matplotlib), started ahead of the
// table where the source tree is here: its imports take most of its time, so it starts when a run
// slot first stays empty at the sweep's end and draws when told, once the table is written.
class Chart {
 public:
  Chart(const fs::path& dir) : dir_(dir) {
#ifdef GRANFV_SOURCE_DIR
    tool_ = std::string(GRANFV_SOURCE_DIR) + "/tools/sweep_chart.py";
#endif
  }
  ~Chart() { finish(false); }
  void start() {
    if (pid_ >= 0 || tool_.empty() || !fs::exists(tool_) || !fs::exists("/usr/bin/python3")) return;
    int ends[2];
    if (pipe2(ends, O_CLOEXEC) != 0) return;  // no early start: draw() starts it
    pid_ = spawn({"/usr/bin/python3", tool_, (dir_ / "sweep.csv").string(), "-o", png(), "--when-told"}, log(), 0,
                 ends[0]);
    close(ends[0]);
    tell_ = ends[1];
  }
  // draws the chart of the table written (true: the chart is there)
  bool draw() {
    start();
    return finish(true);
  }

 private:
  std::string png() const { return (dir_ / "sweep.png").string(); }
  std::string log() const { return (dir_ / "chart_log.txt").string(); }
  bool finish(bool go) {
    if (pid_ < 0) return false;
    if (go) (void)!write(tell_, "draw\n", 5);
    close(tell_);
    int status = 0;
    const bool drawn = waitpid(pid_, &status, 0) == pid_ && WIFEXITED(status) && WEXITSTATUS(status) == 0 && go;
    pid_ = -1;
    if (drawn) fs::remove(log());
    return drawn;
  }
  fs::path dir_;
  std::string tool_;
  pid_t pid_ = -1;
  int tell_ = -1;
};

// One line of a CSV split at commas (the runs' summaries quote nothing).
std::vector<std::string> split(const std::string& line, char by = ',') {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, by);) out.push_back(x);
  if (!line.empty() && line.back() == by) out.push_back("");
  return out;
}

// --set KEY=V1,V2,...: the swept keys and their values
std::vector<Axis> parse_axes(const std::vector<std::string>& sets) {
  std::vector<Axis> axes;
  for (const auto& text : sets) {
    const SceneOverride o = parse_override(text, "--set");
    Axis a{o.key, split(o.value)};
    for (const auto& v : a.values)
      if (v.empty()) throw InputError("command line", "--set " + text, "an empty value (expected KEY=V1,V2,... without empty entries)");
    for (const auto& b : axes)
      if (b.key == a.key) throw InputError("command line", "--set " + text, "the key " + a.key + " is swept twice");
    axes.push_back(std::move(a));
  }
  return axes;
}

// every combination of the axes' values, the last key fastest
std::vector<std::vector<SceneOverride>> combinations(const std::vector<Axis>& axes) {
  std::vector<std::vector<SceneOverride>> combos(1);
  for (const auto& a : axes) {
    std::vector<std::vector<SceneOverride>> next;
    for (const auto& c : combos)
      for (const auto& v : a.values) {
        auto d = c;
        d.push_back({a.key, v});
        next.push_back(std::move(d));
      }
    combos = std::move(next);
  }
  return combos;
}

// run_NNNN per combination in dir; a run already there that finished with the same parameters
// keeps its exit code (-1: to run) and its wall time
void find_runs(const fs::path& dir, const std::vector<std::vector<SceneOverride>>& combos, std::vector<fs::path>& run_dirs,
               std::vector<int>& exit_codes, std::vector<double>& wall) {
  for (std::size_t i = 0; i < combos.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "run_%04zu", i);
    run_dirs.push_back(dir / name);
    const fs::path params = run_dirs.back() / "parameters.txt";
    if (fs::exists(params) && read_text(params) != parameter_text(combos[i]))
      throw InputError(run_dirs.back().string(), "",
                       "holds a run of other parameters than this sweep's; sweep into another --out or remove it");
    const fs::path code = run_dirs.back() / "exit_code";
    if (fs::exists(code)) exit_codes[i] = std::atoi(read_text(code).c_str());
    if (exit_codes[i] >= 0 && fs::exists(run_dirs[i] / "wall_s")) wall[i] = std::atof(read_text(run_dirs[i] / "wall_s").c_str());
  }
}

// sweep.csv: per run its parameters, status, exit code, wall time and summary row; counts the
// failed runs
std::string sweep_table(const std::vector<Axis>& axes, const std::vector<std::vector<SceneOverride>>& combos,
                        const std::vector<fs::path>& run_dirs, const std::vector<std::string>& scene_names,
                        const std::vector<int>& exit_codes, const std::vector<double>& wall, std::size_t& failed) {
  std::string header, table;
  std::vector<std::string> summary_columns;
  for (std::size_t i = 0; i < combos.size(); ++i) {
    const fs::path summary = run_dirs[i] / (scene_names[i] + "_summary.csv");
    if (exit_codes[i] == 0 && fs::exists(summary) && summary_columns.empty()) {
      std::istringstream s(read_text(summary));
      std::string line;
      std::getline(s, line);
      summary_columns = split(line);
    }
  }
  header = "run";
  for (const auto& a : axes) header += "," + a.key;
  header += ",status,exit_code,wall_s";
  for (const auto& c : summary_columns) header += "," + c;
  for (std::size_t i = 0; i < combos.size(); ++i) {
    std::string row = run_dirs[i].filename().string();
    for (const auto& o : combos[i]) row += "," + o.value;
    const int code = exit_codes[i];
    row += std::string(",") + (code == 0 ? "ok" : code < 0 ? "not run" : "failed") + "," + (code < 0 ? "" : std::to_string(code));
    char seconds[32] = "";
    if (wall[i] >= 0) std::snprintf(seconds, sizeof seconds, "%.3f", wall[i]);
    row += std::string(",") + seconds;
    std::vector<std::string> values(summary_columns.size());
    const fs::path summary = run_dirs[i] / (scene_names[i] + "_summary.csv");
    if (code == 0 && fs::exists(summary)) {
      std::istringstream s(read_text(summary));
      std::string head_line, value_line;
      std::getline(s, head_line), std::getline(s, value_line);
      const auto names = split(head_line), got = split(value_line);
      for (std::size_t k = 0; k < names.size() && k < got.size(); ++k)
        for (std::size_t j = 0; j < summary_columns.size(); ++j)
          if (summary_columns[j] == names[k]) values[j] = got[k];
    }
    for (const auto& v : values) row += "," + v;
    table += row + "\n";
    failed += code != 0 && code >= 0;
  }
  return header + "\n" + table;
}

}  // namespace

int run_sweep(const SweepOptions& opt) {
  if (opt.sets.empty()) throw InputError("command line", "--set", "give at least one KEY=V1,V2,... to sweep");
  if (opt.jobs < 1) throw InputError("command line", "--jobs", "expected at least 1 run at once");
  const std::vector<Axis> axes = parse_axes(opt.sets);
  // every combination, the last key fastest; each scene read (and so checked) before any run
  const std::vector<std::vector<SceneOverride>> combos = combinations(axes);
  if (combos.size() > 10000) throw InputError("command line", "--set", "more than 10000 runs (" + std::to_string(combos.size()) + ")");
  std::vector<std::string> scene_names;  // each run's summary is <name>_summary.csv
  for (const auto& c : combos) scene_names.push_back(read_scene(opt.scene, c).name);
  const Scene base = read_scene(opt.scene);
  const fs::path dir = opt.output_directory.empty() ? fs::path(base.output_directory) / (base.name + "_sweep") : fs::path(opt.output_directory);
  // runs already there: kept when finished with the same parameters
  std::vector<fs::path> run_dirs;
  std::vector<int> exit_codes(combos.size(), -1);
  std::vector<double> wall(combos.size(), -1.0);  // each run's process, start to exit [s]
  find_runs(dir, combos, run_dirs, exit_codes, wall);
  std::error_code made;
  fs::create_directories(dir, made);
  if (made) throw InputError(dir.string(), "", "cannot create the sweep's directory (" + made.message() + ")");
  const std::size_t kept = exit_codes.size() - std::count(exit_codes.begin(), exit_codes.end(), -1);
  std::printf("sweep of %s: %zu runs in %s (%zu kept from before), %d at once\n", opt.scene.c_str(), combos.size(),
              dir.c_str(), kept, opt.jobs);
  std::fflush(stdout);
  // the runs, jobs at once
  std::map<pid_t, std::size_t> running;
  std::map<pid_t, std::chrono::steady_clock::time_point> started;
  std::size_t next = 0;
  bool interrupted = false;
  Chart chart(dir);
  auto finish = [&](pid_t pid, int status) {
    const std::size_t i = running.at(pid);
    running.erase(pid);
    wall[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started.at(pid)).count();
    started.erase(pid);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code == 130 || stop_requested() != 0) return;  // interrupted: run again next time
    exit_codes[i] = code;
    write_file_atomically((run_dirs[i] / "wall_s").string(), std::to_string(wall[i]) + "\n");
    write_file_atomically((run_dirs[i] / "exit_code").string(), std::to_string(code) + "\n");
    std::printf("%s: %s%s\n", run_dirs[i].filename().c_str(), code == 0 ? "done" : "FAILED, exit ",
                code == 0 ? "" : (std::to_string(code) + " (see " + (run_dirs[i] / "log.txt").string() + ")").c_str());
    std::fflush(stdout);
  };
  while (next < combos.size() || !running.empty()) {
    if (stop_requested() != 0 && !interrupted) {
      interrupted = true;
      for (const auto& [pid, i] : running) kill(pid, SIGTERM);
    }
    while (!interrupted && running.size() < static_cast<std::size_t>(opt.jobs) && next < combos.size()) {
      const std::size_t i = next++;
      if (exit_codes[i] >= 0) continue;
      fs::create_directories(run_dirs[i]);
      write_file_atomically((run_dirs[i] / "parameters.txt").string(), parameter_text(combos[i]));
      const pid_t pid = start_run(opt, combos[i], run_dirs[i]);
      running[pid] = i;
      started[pid] = std::chrono::steady_clock::now();
    }
    if (running.empty()) break;
    if (!interrupted && next == combos.size() && running.size() < static_cast<std::size_t>(opt.jobs)) chart.start();
    // a stop signal is taken by its own thread (common/interrupt.hpp) and interrupts no call
    // here: poll the children and the stop request
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) finish(pid, status);
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // the table: the parameters, the exit code and each run's summary row (app/simulation.cpp)
  std::size_t failed = 0;
  const std::string table = sweep_table(axes, combos, run_dirs, scene_names, exit_codes, wall, failed);
  const std::string csv = (dir / "sweep.csv").string();
  write_file_atomically(csv, table);
  std::printf("summary: %s (%zu of %zu runs failed)\n", csv.c_str(), failed, combos.size());
  if (!interrupted) {
    if (chart.draw()) std::printf("chart: %s\n", (dir / "sweep.png").c_str());
    else if (fs::exists(dir / "chart_log.txt")) std::printf("no chart (see %s)\n", (dir / "chart_log.txt").c_str());
  }
  if (interrupted) return 130;
  return failed > 0 ? 3 : 0;
}

}  // namespace granfv
