#include "chute/profile.hpp"

#include <cmath>
#include <stdexcept>

namespace granfv {

ChuteProfile::ChuteProfile() : ChuteProfile({ChuteSegment{1.0, 0.0, 0.0}}) {}

ChuteProfile::ChuteProfile(std::vector<ChuteSegment> segments, double x_start)
    : segments_(std::move(segments)), origin_(x_start) {
  if (segments_.empty()) throw std::invalid_argument("chute profile needs at least one segment");
  double x = 0, X = 0, Z = 0;
  for (const auto& s : segments_) {
    if (!(s.length > 0)) throw std::invalid_argument("chute segment length must be > 0");
    x_start_.push_back(x);
    X_start_.push_back(X);
    Z_start_.push_back(Z);
    const double z0 = s.zeta_start, z1 = s.zeta_end;
    if (z0 == z1) {
      X += s.length * std::cos(z0);
      Z -= s.length * std::sin(z0);
    } else {  // circular arc, zeta(s) = z0 - k s: X = (sin z0 - sin zeta)/k, Z = (cos z0 - cos zeta)/k
      const double k = (z0 - z1) / s.length;
      X += (std::sin(z0) - std::sin(z1)) / k;
      Z += (std::cos(z0) - std::cos(z1)) / k;
    }
    x += s.length;
  }
}

int ChuteProfile::segment_of(double x) const {
  x = local_x(x);
  int i = static_cast<int>(segments_.size()) - 1;
  while (i > 0 && x < x_start_[i]) --i;
  return i;
}

double ChuteProfile::zeta(double x) const {
  const int i = segment_of(x);
  const auto& s = segments_[i];
  const double local = local_x(x) - x_start_[i];
  if (local <= 0) return s.zeta_start;
  if (local >= s.length) return s.zeta_end;
  return s.zeta_start + (s.zeta_end - s.zeta_start) * local / s.length;
}

double ChuteProfile::kappa(double x) const {
  const int i = segment_of(x);
  const auto& s = segments_[i];
  const double local = local_x(x) - x_start_[i];
  if (local < 0 || local > s.length) return 0.0;
  return (s.zeta_start - s.zeta_end) / s.length;  // kappa = -dzeta/dx
}

SlopeGeometry ChuteProfile::local(double x) const {
  const double z = zeta(x);
  return {std::sin(z), std::cos(z), kappa(x)};
}

std::array<double, 3> ChuteProfile::to_physical(double x, double y, double e) const {
  const int i = segment_of(x);
  const auto& s = segments_[i];
  const double local = local_x(x) - x_start_[i];
  double X = X_start_[i], Z = Z_start_[i];
  const double z = zeta(x);
  if (s.zeta_start == s.zeta_end || local <= 0 || local >= s.length) {
    // plane part (also the extension of the end planes beyond the profile)
    double zs = s.zeta_start, off = local;
    if (local > s.length && s.zeta_start != s.zeta_end) {
      const double k = (s.zeta_start - s.zeta_end) / s.length;
      X += (std::sin(s.zeta_start) - std::sin(s.zeta_end)) / k;
      Z += (std::cos(s.zeta_start) - std::cos(s.zeta_end)) / k;
      zs = s.zeta_end;
      off = local - s.length;
    }
    X += off * std::cos(zs);
    Z -= off * std::sin(zs);
  } else {
    const double k = (s.zeta_start - s.zeta_end) / s.length;
    X += (std::sin(s.zeta_start) - std::sin(z)) / k;
    Z += (std::cos(s.zeta_start) - std::cos(z)) / k;
  }
  return {X + e * std::sin(z), y, Z + e * std::cos(z)};
}

std::array<double, 3> ChuteProfile::downslope(double x) const {
  const double z = zeta(x);
  return {std::cos(z), 0.0, -std::sin(z)};
}

}  // namespace granfv
