// What sim/ needs of a mesh file: that it is a readable mesh and how big it is.
// OBJ (v/f lines), STL (ASCII and binary) and PLY (ASCII and binary_little_endian,
// binary_big_endian) are read for their vertices and face count only; the
// triangles themselves are read by viz/ with VTK's readers.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sim/math.hpp"

namespace ava {

struct MeshInfo {
  Vec3 min = Vec3::Zero();   ///< bounding box, file units (taken as metres)
  Vec3 max = Vec3::Zero();
  std::int64_t vertices = 0;
  std::int64_t faces = 0;
};

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::int64_t kMaxMeshFileBytes = 512ll << 20;  ///< 512 MiB: larger files are refused as "huge"
inline constexpr std::int64_t kMaxMeshTriangles = 5'000'000;    ///< more triangles than a workstation CAD export needs

/// Reads the file's vertices and faces; throws MeshError with a one-line reason
/// (missing, unreadable, empty, not a mesh, huge, non-finite coordinates).
MeshInfo read_mesh_info(const std::string& path);

}  // namespace ava
