#include "parallel/ranks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#ifdef GRANFV_MPI
#include <mpi.h>
#endif

namespace granfv {

#ifdef GRANFV_MPI

namespace {

bool started = false;
int world_rank = 0, world_size = 1;

// x over every rank by op
template <class T>
T reduce(T x, MPI_Datatype type, MPI_Op op) {
  if (started) MPI_Allreduce(MPI_IN_PLACE, &x, 1, type, op, MPI_COMM_WORLD);
  return x;
}

// The decomposition's exchanges over MPI: per stage, each peer's cells packed in their
// (ascending) order, non-blocking sends and receives.
class MpiExchange final : public RankExchange {
 public:
  explicit MpiExchange(const Decomposition& d) : d_(d), send_(d.peers.size()) {}

  void start(const double* U, int components, int n) override {
    const std::size_t np = d_.peers.size();
    requests_.resize(2 * np);
    std::size_t total = 0;
    for (const auto& peer : d_.peers) total += peer.recv.size();
    in_.resize(total * components);
    std::size_t at = 0;
    for (std::size_t p = 0; p < np; ++p) {
      const auto& peer = d_.peers[p];
      const int count = static_cast<int>(peer.recv.size()) * components;
      MPI_Irecv(in_.data() + at, count, MPI_DOUBLE, peer.rank, 17, MPI_COMM_WORLD, &requests_[p]);
      at += count;
    }
    for (std::size_t p = 0; p < np; ++p) {
      const auto& peer = d_.peers[p];
      auto& out = send_[p];
      out.resize(peer.send.size() * components);
      std::size_t k = 0;
      for (int c : peer.send)
        for (int v = 0; v < components; ++v) out[k++] = U[static_cast<std::size_t>(v) * n + c];
      MPI_Isend(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, peer.rank, 17, MPI_COMM_WORLD, &requests_[np + p]);
    }
  }
  const std::vector<double>& finish() override {
    MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
    return in_;
  }
  void min(double* values, int count) override {
    MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  }
  std::string finish_stage(double* values, int count, long cell, const std::string& message) override {
    // the failing cell as a double (exact below 2^53), last
    reduced_.assign(values, values + count);
    reduced_.push_back(cell >= 0 ? static_cast<double>(cell) : INFINITY);
    MPI_Allreduce(MPI_IN_PLACE, reduced_.data(), count + 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    std::copy_n(reduced_.data(), count, values);
    const double lowest = reduced_[count];
    if (!std::isfinite(lowest)) return {};
    return Ranks::broadcast(message, d_.owner_of_cell(static_cast<int>(lowest)));  // a failing cell is an owned one
  }

 private:
  const Decomposition& d_;
  std::vector<std::vector<double>> send_;
  std::vector<double> in_, reduced_;
  std::vector<MPI_Request> requests_;
};

}  // namespace

void Ranks::start(int& argc, char**& argv) {
  // under mpirun (Open MPI) or srun (Slurm) only: a plain run stays one process without MPI
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE") && !std::getenv("PMIX_RANK")) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
}
void Ranks::stop() {
  if (started) MPI_Finalize();
  started = false;
}
int Ranks::rank() { return world_rank; }
int Ranks::size() { return world_size; }
double Ranks::max(double x) { return reduce(x, MPI_DOUBLE, MPI_MAX); }
long Ranks::min(long x) { return reduce(x, MPI_LONG, MPI_MIN); }
long Ranks::sum(long x) { return reduce(x, MPI_LONG, MPI_SUM); }
int Ranks::max(int x) { return reduce(x, MPI_INT, MPI_MAX); }
std::string Ranks::broadcast(const std::string& text, int from) {
  if (!started) return text;
  long length = static_cast<long>(text.size());
  MPI_Bcast(&length, 1, MPI_LONG, from, MPI_COMM_WORLD);
  if (length == 0) return {};
  std::string out = world_rank == from ? text : std::string(static_cast<std::size_t>(length), '\0');
  MPI_Bcast(out.data(), static_cast<int>(length), MPI_CHAR, from, MPI_COMM_WORLD);
  return out;
}
void Ranks::distribute(const std::function<void(int, std::string&)>& part, std::string& bytes) {
  if (!started) return;
  if (world_rank != 0) {
    MPI_Status status;
    MPI_Probe(0, 0, MPI_COMM_WORLD, &status);
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    bytes.resize(static_cast<std::size_t>(length));
    MPI_Recv(bytes.data(), length, MPI_CHAR, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return;
  }
  for (int r = 1; r < world_size; ++r) {  // one part at a time, in one buffer
    part(r, bytes);
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("Ranks::distribute: a part of " + std::to_string(bytes.size()) +
                               " bytes, more than one message holds");
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, r, 0, MPI_COMM_WORLD);
  }
}
void Ranks::gather(const std::vector<double>& mine, Gathered& all) {
  if (!started) {
    all.values = mine;
    all.offsets = {0, static_cast<int>(mine.size())};
    return;
  }
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(world_size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  gather(mine, all, counts);  // the counts are the root's only: the others' are not read
}
void Ranks::gather(const std::vector<double>& mine, Gathered& all, const std::vector<int>& counts) {
  if (!started) {
    all.values = mine;
    all.offsets = {0, static_cast<int>(mine.size())};
    return;
  }
  all.offsets.assign(world_size + 1, 0);
  if (world_rank == 0) {
    for (int r = 0; r < world_size; ++r) all.offsets[r + 1] = all.offsets[r] + counts[r];
    all.values.resize(all.offsets[world_size]);
  }
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.values.data(), counts.data(),
              all.offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
}
void Ranks::min(std::vector<double>& values) {
  if (started) MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
}
void Ranks::all_to_all(const std::vector<std::vector<double>>& to, std::vector<std::vector<double>>& from) {
  if (!started) {
    from = to;
    return;
  }
  std::vector<int> send_counts(world_size), recv_counts(world_size), send_at(world_size + 1, 0), recv_at(world_size + 1, 0);
  for (int r = 0; r < world_size; ++r) send_counts[r] = static_cast<int>(to[r].size());
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < world_size; ++r) {
    send_at[r + 1] = send_at[r] + send_counts[r];
    recv_at[r + 1] = recv_at[r] + recv_counts[r];
  }
  std::vector<double> out(send_at[world_size]), in(recv_at[world_size]);
  for (int r = 0; r < world_size; ++r) std::copy(to[r].begin(), to[r].end(), out.begin() + send_at[r]);
  MPI_Alltoallv(out.data(), send_counts.data(), send_at.data(), MPI_DOUBLE, in.data(), recv_counts.data(), recv_at.data(),
                MPI_DOUBLE, MPI_COMM_WORLD);
  from.assign(world_size, {});
  for (int r = 0; r < world_size; ++r) from[r].assign(in.begin() + recv_at[r], in.begin() + recv_at[r + 1]);
}
void Ranks::sum(std::vector<int>& values) {
  if (started) MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
}
std::unique_ptr<RankExchange> Ranks::exchange(const Decomposition& decomposition) {
  return std::make_unique<MpiExchange>(decomposition);
}

#else  // a build without MPI: this process alone

void Ranks::start(int&, char**&) {}
void Ranks::stop() {}
int Ranks::rank() { return 0; }
int Ranks::size() { return 1; }
double Ranks::max(double x) { return x; }
long Ranks::min(long x) { return x; }
int Ranks::max(int x) { return x; }
long Ranks::sum(long x) { return x; }
std::string Ranks::broadcast(const std::string& text, int) { return text; }
void Ranks::distribute(const std::function<void(int, std::string&)>&, std::string&) {}
void Ranks::gather(const std::vector<double>& mine, Gathered& all) {
  all.values = mine;
  all.offsets = {0, static_cast<int>(mine.size())};
}
void Ranks::gather(const std::vector<double>& mine, Gathered& all, const std::vector<int>&) { gather(mine, all); }
void Ranks::min(std::vector<double>&) {}
void Ranks::all_to_all(const std::vector<std::vector<double>>& to, std::vector<std::vector<double>>& from) { from = to; }
void Ranks::sum(std::vector<int>&) {}
std::unique_ptr<RankExchange> Ranks::exchange(const Decomposition&) {
  throw std::logic_error("Ranks::exchange: this build has no MPI");
}

#endif

}  // namespace granfv
