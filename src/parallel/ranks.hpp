// The processes of a run (docs/distributed.md): MPI's world under mpirun, or this process alone
// (a build without MPI, or a run not started by mpirun). Collective calls: every rank makes the
// same ones in the same order.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/decomposition.hpp"
#include "solver/rank_exchange.hpp"

namespace granfv {

class Ranks {
 public:
  // Starts MPI where the process was started by mpirun (or srun) and the build has MPI; once.
  static void start(int& argc, char**& argv);
  static void stop();
  static int rank();
  static int size();
  static bool root() { return rank() == 0; }
  static bool distributed() { return size() > 1; }

  static double max(double x);
  static long min(long x);
  static int max(int x);
  static long sum(long x);
  // Each entry becomes its minimum over the ranks (one reduction).
  static void min(std::vector<double>& values);
  // from's text, on every rank (one message where it is empty)
  static std::string broadcast(const std::string& text, int from);
  // On the root, part(r, bytes) for every other rank r, sent to r, one after another; on the
  // others, their part into bytes (in both, bytes' memory is used again)
  static void distribute(const std::function<void(int, std::string&)>& part, std::string& bytes);
  // Every rank's values, in rank order, on the root (empty elsewhere): rank r's are
  // values[offsets[r] .. offsets[r + 1]). Kept by the caller: its memory is reused.
  struct Gathered {
    std::vector<double> values;
    std::vector<int> offsets;
    const double* begin(int r) const { return values.data() + offsets[r]; }
    const double* end(int r) const { return values.data() + offsets[r + 1]; }
  };
  static void gather(const std::vector<double>& mine, Gathered& all);
  // The same where every rank knows each rank's count (one message fewer).
  static void gather(const std::vector<double>& mine, Gathered& all, const std::vector<int>& counts);
  // to[q] sent to rank q; from[q] what rank q sent this one (every rank calls it).
  static void all_to_all(const std::vector<std::vector<double>>& to, std::vector<std::vector<double>>& from);
  // Each entry summed over the ranks.
  static void sum(std::vector<int>& values);

  // The solver's exchanges for this rank's part of a decomposition.
  static std::unique_ptr<RankExchange> exchange(const Decomposition& decomposition);
};

}  // namespace granfv
