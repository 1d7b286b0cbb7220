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
  // receives (Decomposition::Peer::recv), peer by peer, cell by cell, in exchange for the cells
  // it sends. start() sends (non-blocking) and returns; finish() waits for what comes in and
  // returns it (valid until the next start). U may change between the two, but for the cells sent.
  virtual void start(const double* U, int components, int n) = 0;
  virtual const std::vector<double>& finish() = 0;
  // Each of count values becomes its minimum over the ranks.
  virtual void min(double* values, int count) = 0;
  // After a stage's update, in one reduction over the ranks: each of count values becomes its
  // minimum (a value that one rank owns, held as +inf by every other, becomes the owner's to the
  // bit), and the message of the rank with the lowest failing cell is returned (cell: this
  // rank's lowest, or a negative number for none; empty where no rank failed).
  virtual std::string finish_stage(double* values, int count, long cell, const std::string& message) = 0;
};

}  // namespace granfv
