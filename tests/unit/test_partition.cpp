// METIS partitions of the mesh (mesh/partition.hpp): every part holds cells, the balance is
// METIS's (3 % by default), the edge cut and the halos are counted right, and a partition is the
// same for the same mesh and part count.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <set>
#include <thread>

#include "common/interrupt.hpp"
#include "mesh/partition.hpp"
#include "test_support.hpp"

using namespace granfv;

TEST(Partition, PartsAreBalancedAndTheCutIsCountedRight) {
  const Mesh m = test::rectangle(0, 2, 0, 1, 0.05);
  for (int parts : {1, 2, 3, 7, 16}) {
    const Partition p = partition_mesh(m, parts);
    ASSERT_EQ(p.part.size(), static_cast<std::size_t>(m.n_cells));
    std::vector<int> count(parts, 0);
    for (int q : p.part) {
      ASSERT_GE(q, 0);
      ASSERT_LT(q, parts);
      ++count[q];
    }
    for (int k : count) EXPECT_GT(k, 0) << parts << " parts";
    EXPECT_LE(p.imbalance, 1.031) << parts << " parts";
    long cut = 0;
    std::vector<std::set<int>> ghosts(parts);
    for (int e = 0; e < m.n_edges; ++e) {
      const int a = m.edge_cells[e][0], b = m.edge_cells[e][1];
      if (b >= 0 && p.part[a] != p.part[b]) {
        ++cut;
        ghosts[p.part[a]].insert(b);
        ghosts[p.part[b]].insert(a);
      }
    }
    long halo = 0;
    for (const auto& g : ghosts) halo += static_cast<long>(g.size());
    EXPECT_EQ(p.edge_cut, cut);
    EXPECT_EQ(p.halo_cells_depth1, halo);
    EXPECT_GE(p.halo_cells_depth2, p.halo_cells_depth1);
    if (parts == 1) EXPECT_EQ(p.edge_cut, 0);
    EXPECT_EQ(partition_mesh(m, parts).part, p.part);  // deterministic
  }
}

// A stop signal while METIS partitions (distributed runs repartition as they go): METIS traps
// SIGTERM for the length of each call (GKlib's gk_sigtrap) and, with a handler of granfv's
// own, a SIGTERM in a call ended it with METIS's error. The stop signals are blocked in every
// thread and taken by granfv's own (common/interrupt.hpp): every call completes and the signal
// is recorded. In a child process: the signals' disposition and the record are process-wide.
TEST(Partition, AStopSignalDuringAMetisCallIsRecordedAndTheCallCompletes) {
  const Mesh m = test::rectangle(0, 4, 0, 2, 0.02);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    install_stop_handlers();
    std::atomic<bool> done{false};
    std::thread sender([&] {
      for (int k = 0; k < 200 && !done.load(); ++k) {
        kill(getpid(), k % 2 ? SIGTERM : SIGUSR1);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
    int code = 0, calls = 0;
    const auto start = std::chrono::steady_clock::now();
    try {
      while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(400) || calls < 5) {
        partition_mesh(m, 8);
        ++calls;
      }
    } catch (const std::exception&) {
      code = 3;  // a call ended by METIS's trap
    }
    done.store(true);
    sender.join();
    if (code == 0 && stop_requested() != SIGTERM && stop_requested() != SIGUSR1) code = 4;
    std::_Exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: a METIS call failed; 4: no stop request recorded";
}
