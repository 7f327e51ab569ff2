#include "bench/render/mesh_data.h"

#include <cmath>

namespace deltabench::render {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

void Vertex(MeshData* m, double x, double y, double z, double nx, double ny, double nz) {
  for (double v : {x, y, z, nx, ny, nz}) m->vertices.push_back(static_cast<float>(v));
}

std::uint32_t Count(const MeshData& m) { return static_cast<std::uint32_t>(m.vertices.size() / 6); }

void Triangle(MeshData* m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m->indices.push_back(a);
  m->indices.push_back(b);
  m->indices.push_back(c);
}

// a disc of radius 1 in the plane z = z0 facing +z (up) or -z
void Disc(MeshData* m, int segments, double z0, bool up) {
  const std::uint32_t centre = Count(*m);
  const double nz = up ? 1.0 : -1.0;
  Vertex(m, 0.0, 0.0, z0, 0.0, 0.0, nz);
  for (int i = 0; i <= segments; ++i) {
    const double a = kTwoPi * i / segments;
    Vertex(m, std::cos(a), std::sin(a), z0, 0.0, 0.0, nz);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t p = centre + 1 + static_cast<std::uint32_t>(i);
    if (up) {
      Triangle(m, centre, p, p + 1);
    } else {
      Triangle(m, centre, p + 1, p);
    }
  }
}

}  // namespace

MeshData UnitBox() {
  MeshData m;
  // each face: normal n, two in-plane axes u, v with u x v = n
  const int faces[6][9] = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {-1, 0, 0, 0, 0, 1, 0, 1, 0},
                           {0, 1, 0, 0, 0, 1, 1, 0, 0}, {0, -1, 0, 1, 0, 0, 0, 0, 1},
                           {0, 0, 1, 1, 0, 0, 0, 1, 0}, {0, 0, -1, 0, 1, 0, 1, 0, 0}};
  for (const auto& f : faces) {
    const std::uint32_t base = Count(m);
    for (int k = 0; k < 4; ++k) {
      const double su = (k == 1 || k == 2) ? 0.5 : -0.5;
      const double sv = (k >= 2) ? 0.5 : -0.5;
      Vertex(&m, 0.5 * f[0] + su * f[3] + sv * f[6], 0.5 * f[1] + su * f[4] + sv * f[7],
             0.5 * f[2] + su * f[5] + sv * f[8], f[0], f[1], f[2]);
    }
    Triangle(&m, base, base + 1, base + 2);
    Triangle(&m, base, base + 2, base + 3);
  }
  return m;
}

MeshData UnitCylinder(int segments) {
  MeshData m;
  for (int i = 0; i <= segments; ++i) {
    const double a = kTwoPi * i / segments;
    const double c = std::cos(a);
    const double s = std::sin(a);
    Vertex(&m, c, s, -0.5, c, s, 0.0);
    Vertex(&m, c, s, 0.5, c, s, 0.0);
  }
  for (int i = 0; i < segments; ++i) {
    const auto k = static_cast<std::uint32_t>(2 * i);
    Triangle(&m, k, k + 2, k + 3);
    Triangle(&m, k, k + 3, k + 1);
  }
  Disc(&m, segments, 0.5, true);
  Disc(&m, segments, -0.5, false);
  return m;
}

MeshData UnitSphere(int stacks, int slices) {
  MeshData m;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = 0.5 * kTwoPi * i / stacks;  // from +z down to -z
    for (int j = 0; j <= slices; ++j) {
      const double phi = kTwoPi * j / slices;
      const double x = std::sin(theta) * std::cos(phi);
      const double y = std::sin(theta) * std::sin(phi);
      const double z = std::cos(theta);
      Vertex(&m, x, y, z, x, y, z);
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = static_cast<std::uint32_t>(i) * row + static_cast<std::uint32_t>(j);
      const std::uint32_t b = a + row;
      if (i != 0) Triangle(&m, a, b, a + 1);
      if (i != stacks - 1) Triangle(&m, a + 1, b, b + 1);
    }
  }
  return m;
}

MeshData UnitCone(int segments) {
  MeshData m;
  const double k = 1.0 / std::sqrt(2.0);  // slope 45° for a unit radius and unit height
  for (int i = 0; i <= segments; ++i) {
    const double a = kTwoPi * i / segments;
    const double c = std::cos(a);
    const double s = std::sin(a);
    Vertex(&m, c, s, 0.0, k * c, k * s, k);
    Vertex(&m, 0.0, 0.0, 1.0, k * c, k * s, k);
  }
  for (int i = 0; i < segments; ++i) {
    const auto q = static_cast<std::uint32_t>(2 * i);
    Triangle(&m, q, q + 2, q + 1);
  }
  Disc(&m, segments, 0.0, false);
  return m;
}

}  // namespace deltabench::render
