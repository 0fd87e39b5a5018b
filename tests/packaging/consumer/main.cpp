#include <soaring/soaring.hpp>
#include <cmath>
#include <cstdio>
int main() {
  soaring::WindParams p;
  p.n = 16;
  p.seed = 7;
  soaring::FourierWind wind(p);
  const soaring::Vec3 w = wind.velocity(soaring::Vec3{1.0, 2.0, 3.0});
  std::printf("w = %g %g %g\n", w.x, w.y, w.z);
  return (std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z) && (w.x != 0.0 || w.y != 0.0 || w.z != 0.0)) ? 0 : 1;
}
