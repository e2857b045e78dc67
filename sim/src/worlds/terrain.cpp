#include "terrain.hpp"
#include "kestrel/portable_random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kestrel::sim::gen {

HeightField::HeightField(double x_min, double y_min, double x_max, double y_max, double cell_size)
    : x0(x_min), y0(y_min), cell(cell_size) {
  if (!(cell_size > 0) || !(x_max > x_min) || !(y_max > y_min)) throw std::invalid_argument("HeightField: empty area");
  nx = int(std::ceil((x_max - x_min) / cell)) + 1;
  ny = int(std::ceil((y_max - y_min) / cell)) + 1;
  z.assign(size_t(nx) * size_t(ny), 0.0);
}

double HeightField::height(double x, double y) const {
  const double gx = std::clamp((x - x0) / cell, 0.0, double(nx - 1)), gy = std::clamp((y - y0) / cell, 0.0, double(ny - 1));
  const int ix = std::min(int(gx), nx - 2), iy = std::min(int(gy), ny - 2);
  const double u = gx - ix, v = gy - iy;
  const double z00 = at_vertex(ix, iy), z10 = at_vertex(ix + 1, iy), z01 = at_vertex(ix, iy + 1),
               z11 = at_vertex(ix + 1, iy + 1);
  // The cell's diagonal runs from (0, 0) to (1, 1), as add_to() splits it.
  if (u >= v) return z00 + u * (z10 - z00) + v * (z11 - z10);
  return z00 + v * (z01 - z00) + u * (z11 - z01);
}

double HeightField::min_height() const { return *std::min_element(z.begin(), z.end()); }

void HeightField::add_to(MeshBuilder* mesh) const {
  auto p = [&](int ix, int iy) { return Vec3(x0 + ix * cell, y0 + iy * cell, at_vertex(ix, iy)); };
  for (int iy = 0; iy + 1 < ny; ++iy)
    for (int ix = 0; ix + 1 < nx; ++ix) {
      mesh->triangle(p(ix, iy), p(ix + 1, iy), p(ix + 1, iy + 1));
      mesh->triangle(p(ix, iy), p(ix + 1, iy + 1), p(ix, iy + 1));
    }
}

void add_waves(HeightField* h, Rng& rng, double amplitude, double roughness) {
  constexpr int kWaves = 8;
  struct Wave {
    double kx, ky, phase;
  } waves[kWaves];
  for (Wave& w : waves) {
    const double lambda = uni(rng, 4.0, 25.0), dir = uni(rng, 0, 2 * M_PI);
    w = {2 * M_PI / lambda * std::cos(dir), 2 * M_PI / lambda * std::sin(dir), uni(rng, 0, 2 * M_PI)};
  }
  // A sum of n unit sines has variance n / 2: scaled to the wanted 1-sigma.
  const double a = amplitude * std::sqrt(2.0 / kWaves);
  PortableNormal n(0.0, roughness);
  for (int iy = 0; iy < h->ny; ++iy)
    for (int ix = 0; ix < h->nx; ++ix) {
      const double x = h->x0 + ix * h->cell, y = h->y0 + iy * h->cell;
      double s = 0;
      for (const Wave& w : waves) s += std::sin(w.kx * x + w.ky * y + w.phase);
      h->at_vertex(ix, iy) += a * s + (roughness > 0 ? n(rng) : 0.0);
    }
}

void add_mound(HeightField* h, double x, double y, double radius, double height) {
  for (int iy = 0; iy < h->ny; ++iy)
    for (int ix = 0; ix < h->nx; ++ix) {
      const double dx = h->x0 + ix * h->cell - x, dy = h->y0 + iy * h->cell - y;
      const double r2 = (dx * dx + dy * dy) / (radius * radius);
      if (r2 < 16) h->at_vertex(ix, iy) += height * std::exp(-0.5 * r2);
    }
}

void flatten(HeightField* h, double x, double y, double radius) {
  const double level = h->height(x, y);
  for (int iy = 0; iy < h->ny; ++iy)
    for (int ix = 0; ix < h->nx; ++ix) {
      const double r = std::hypot(h->x0 + ix * h->cell - x, h->y0 + iy * h->cell - y);
      if (r >= 2 * radius) continue;
      // 1 inside the pad, a smoothstep down to 0 at twice its radius.
      const double s = r <= radius ? 1.0 : 1.0 - (r - radius) / radius;
      const double w = s * s * (3 - 2 * s);
      double& z = h->at_vertex(ix, iy);
      z = w * level + (1 - w) * z;
    }
}

}  // namespace kestrel::sim::gen
