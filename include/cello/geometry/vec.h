// The 3D vector type of cello's mechanics.
#ifndef CELLO_GEOMETRY_VEC_H
#define CELLO_GEOMETRY_VEC_H

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace cello
{
  /// A point or vector in µm (or a force in pN): 24 bytes, no alignment
  /// requirement, so std::vector<Vec3> is a contiguous array of xyz.
  using Vec3 = Eigen::Vector3d;

  /// A triangle by its three node indices, counter-clockwise seen from
  /// outside (outward normal by the right-hand rule).
  using Facet = std::array<unsigned int, 3>;

  inline Vec3
  to_vec (const std::array<double, 3> &p)
  {
    return Vec3 (p[0], p[1], p[2]);
  }

  /// x0 y0 z0 x1 y1 z1 ...: for files and archives of plain arrays.
  inline std::vector<double>
  flatten (const std::vector<Vec3> &vectors)
  {
    std::vector<double> flat;
    flat.reserve (3 * vectors.size ());
    for (const Vec3 &v : vectors)
      flat.insert (flat.end (), {v[0], v[1], v[2]});
    return flat;
  }
} // namespace cello

#endif
