// What a distributed step needs of the other ranks (docs/distributed.md), without MPI's types:
// the solver calls it; parallel/mpi_ranks.cpp implements it over MPI.
#pragma once
#include <string>
#include <vector>

namespace granfv {

class RankExchange {
 public:
  virtual ~RankExchange() = default;
  // The owners' values of the state U (components arrays of n cells) of the cells this rank
  // receives (Decomposition::Peer::recv), peer by peer, cell by cell, into received; in exchange
  // for the cells it sends.
  virtual void exchange(const double* U, int components, int n, std::vector<double>& received) = 0;
  // Each of count values becomes its minimum over the ranks.
  virtual void min(double* values, int count) = 0;
  // Each of count values becomes its sum over the ranks, where at most one rank holds an entry
  // other than zero (so the sum is that entry, to the bit, for any rank count).
  virtual void combine_disjoint(double* values, int count) = 0;
  // Over the ranks: the message of the rank with the lowest failing cell (cell: this rank's
  // lowest, or a negative number for none); empty where no rank failed.
  virtual std::string first_failure(long cell, const std::string& message) = 0;
};

}  // namespace granfv
