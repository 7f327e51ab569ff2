#pragma once

#include <cstdint>
#include <vector>

namespace deltabench::render {

/// Triangle mesh on the CPU: interleaved (x, y, z, nx, ny, nz) per vertex, counter-
/// clockwise triangles seen from outside.
struct MeshData {
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
};

/// Cube of edge 1 centred on the origin.
MeshData UnitBox();
/// Cylinder of radius 1 and length 1 along z, centred on the origin, with caps.
MeshData UnitCylinder(int segments);
/// Sphere of radius 1 centred on the origin.
MeshData UnitSphere(int stacks, int slices);
/// Cone with a base of radius 1 at z = 0 (capped) and its tip at z = 1.
MeshData UnitCone(int segments);

}  // namespace deltabench::render
