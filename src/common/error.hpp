// Error types shared by every layer. InputError: bad user input (exit code 2);
// RunFailure: the simulation broke down or could not write (exit code 3);
// Interrupted: SIGINT or SIGTERM before the run wrote anything (exit code 130).
#pragma once
#include <stdexcept>
#include <string>

namespace granfv {

// Bad input: a message that names the file, the key or line, what was expected and what was found.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  InputError(const std::string& file, const std::string& where, const std::string& what)
      : std::runtime_error(file + (where.empty() ? "" : ": " + where) + ": " + what) {}
};

// A run that blew up (NaN, negative depth, collapsing time step) or an output that could not be
// written (a full disk, a directory in the way).
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A stop signal that arrived before any output was written (while meshing, say).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granfv
