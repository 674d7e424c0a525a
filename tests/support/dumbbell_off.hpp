// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A closed dumbbell as OFF text, with the part of every face known: two balls
// of radius 1 centred at z = ±1.8 joined by a neck of radius 0.35, as a
// surface of revolution about z (rings of `around` vertices, a pole vertex at
// each end). The neck meets each ball along a concave crease at
// |z| = 1.8 − √(1 − 0.35²); part 0 is the ball at z < 0, 1 the neck, 2 the
// ball at z > 0, by the face's centroid.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace mrf::test {

struct Dumbbell {
  std::string off;
  std::vector<int> part;  // per face, in file order
};

inline Dumbbell dumbbell_off(int rings = 60, int around = 32) {
  constexpr double c = 1.8, neck = 0.35;
  const double crease = c - std::sqrt(1.0 - neck * neck);
  const auto radius = [&](double z) {
    const double dz = std::abs(z) - c;
    const double ball = std::sqrt(std::max(0.0, 1.0 - dz * dz));
    return std::abs(z) < crease ? std::max(ball, neck) : ball;
  };
  std::vector<std::array<double, 3>> v;
  v.push_back({0, 0, -(c + 1)});
  for (int i = 1; i <= rings; ++i) {
    const double z = -(c + 1) + 2 * (c + 1) * i / (rings + 1);
    for (int j = 0; j < around; ++j) {
      const double a = 2 * std::numbers::pi * j / around;
      v.push_back({radius(z) * std::cos(a), radius(z) * std::sin(a), z});
    }
  }
  v.push_back({0, 0, c + 1});
  const int top = static_cast<int>(v.size()) - 1;
  const auto at = [&](int i, int j) { return 1 + (i - 1) * around + (j % around); };
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j < around; ++j) f.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      f.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  for (int j = 0; j < around; ++j) f.push_back({top, at(rings, j), at(rings, j + 1)});
  Dumbbell d;
  d.off = "OFF\n" + std::to_string(v.size()) + " " + std::to_string(f.size()) + " 0\n";
  for (const auto& p : v) d.off += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  for (const auto& t : f) {
    d.off += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    const double z = (v[t[0]][2] + v[t[1]][2] + v[t[2]][2]) / 3;
    d.part.push_back(z < -crease ? 0 : z > crease ? 2 : 1);
  }
  return d;
}

}  // namespace mrf::test
