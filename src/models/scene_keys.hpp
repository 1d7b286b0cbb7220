// The [model] keys a model declares (docs/extending.md, "A model"): the scene parser reads them,
// words its messages from them and the scene hash takes them, so a model's parameters are
// written down once, in its own file.
#pragma once
#include <cmath>
#include <string>
#include <utility>

namespace granfv {

// The factor from a value as a scene gives it to the value held: pi/180 for the unit " degrees"
// (an angle read in degrees, held in radians), else 1 (a model's keys and the basal laws' alike)
inline double held_per_given(const std::string& unit) { return unit == " degrees" ? M_PI / 180.0 : 1.0; }

// How a parameter enters the scene hash (a checkpoint restarts only with its scene's hash):
// always, or with its name where it differs from the default (a key that a scene may add
// without moving the hash of the scenes that leave it out).
enum class KeyHash { always, when_set };

template <class Parameters>
struct ModelKey {
  const char* key;
  const char* unit;             // for messages; " degrees": read in degrees, held in radians
  double low, high;             // the range the scene may give
  bool open_high;               // [low, high) rather than [low, high]
  bool required;                // false: absent keeps the Parameters' default
  double Parameters::*field;    // nullptr: read and checked, not kept
  KeyHash hash = KeyHash::always;
};

// A key of another model that this one refuses, and why (beside the message that names the
// model it belongs to).
struct RefusedKey {
  const char* key;
  const char* why;
};

// Parameters that each lie in their range but do not go together: the key to name and what is
// expected; an empty key where they go together.
using KeyFault = std::pair<std::string, std::string>;

}  // namespace granfv
