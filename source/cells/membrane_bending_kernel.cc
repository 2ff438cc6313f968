#include <cello/cells/membrane_bending_kernel.h>

#include <cmath>
#include <map>
#include <utility>

namespace cello
{
  BendingHinges
  make_bending_hinges (const SurfaceMesh &mesh)
  {
    BendingHinges h;
    h.boundary.assign (mesh.vertices.size (), 0);
    // Directed edge → (the third node of its facet, the facet).
    std::map<std::pair<unsigned int, unsigned int>,
             std::pair<unsigned int, unsigned int>>
      third;
    for (unsigned int t = 0; t < mesh.facets.size (); ++t)
      {
        const Facet &f = mesh.facets[t];
        for (int k = 0; k < 3; ++k)
          third[{f[k], f[(k + 1) % 3]}] = {f[(k + 2) % 3], t};
      }
    for (const auto &[edge, a] : third)
      {
        const auto reverse = third.find ({edge.second, edge.first});
        if (reverse == third.end ())
          {
            h.boundary[edge.first] = h.boundary[edge.second] = 1;
            continue;
          }
        if (edge.first < edge.second)
          {
            h.hinge.push_back (
              {edge.first, edge.second, a.first, reverse->second.first});
            h.facet.push_back ({a.second, reverse->second.second});
          }
      }
    return h;
  }


  void
  compute_curvature (const Vec3               *x,
                     const unsigned int        n_nodes,
                     const std::vector<Facet> &facets,
                     const BendingHinges      &hinges,
                     CurvatureState           &s)
  {
    s.mean_curvature.assign (n_nodes, 0.0);
    s.node_area.assign (n_nodes, 0.0);
    s.facet_area.resize (facets.size ());
    s.facet_normal.resize (facets.size ());
    for (std::size_t t = 0; t < facets.size (); ++t)
      {
        const Facet &f          = facets[t];
        const Vec3   N          = (x[f[1]] - x[f[0]]).cross (x[f[2]] - x[f[0]]);
        const double twice_area = N.norm ();
        s.facet_area[t]         = 0.5 * twice_area;
        s.facet_normal[t]       = N / twice_area;
        for (const unsigned int i : f)
          s.node_area[i] += s.facet_area[t] / 3;
      }
    s.angle.resize (hinges.hinge.size ());
    s.length.resize (hinges.hinge.size ());
    for (std::size_t e = 0; e < hinges.hinge.size (); ++e)
      {
        const unsigned int v0 = hinges.hinge[e][0], v1 = hinges.hinge[e][1];
        const Vec3         edge = x[v1] - x[v0];
        const double       l    = edge.norm ();
        // Facets (v0, v1, a) and (v1, v0, b), counter-clockwise outside.
        const Vec3  &n1 = s.facet_normal[hinges.facet[e][0]];
        const Vec3  &n2 = s.facet_normal[hinges.facet[e][1]];
        const double theta =
          std::atan2 (n1.cross (n2).dot (edge) / l, n1.dot (n2));
        s.angle[e]  = theta;
        s.length[e] = l;
        s.mean_curvature[v0] += 0.25 * l * theta;
        s.mean_curvature[v1] += 0.25 * l * theta;
      }
  }


  std::vector<double>
  total_curvature (const SurfaceMesh &mesh, const BendingHinges &hinges)
  {
    CurvatureState s;
    compute_curvature (mesh.vertices.data (),
                       static_cast<unsigned int> (mesh.vertices.size ()),
                       mesh.facets,
                       hinges,
                       s);
    std::vector<double> c (mesh.vertices.size ());
    for (std::size_t i = 0; i < c.size (); ++i)
      c[i] = 2 * s.mean_curvature[i] / s.node_area[i];
    return c;
  }


  double
  add_membrane_bending_forces (const Vec3                *x,
                               const unsigned int         n_nodes,
                               const std::vector<Facet>  &facets,
                               const BendingHinges       &hinges,
                               const double               kappa,
                               const std::vector<double> &c0,
                               CurvatureState            &s,
                               Vec3                      *f)
  {
    compute_curvature (x, n_nodes, facets, hinges, s);
    // u_i = (2 M_i − c0_i A_i) / A_i; E_i = κ/2 u_i² A_i. Reuse the
    // curvature array for u, and the area array for ∂E/∂A_i.
    double energy = 0;
    for (unsigned int i = 0; i < n_nodes; ++i)
      {
        if (hinges.boundary[i])
          {
            s.mean_curvature[i] = 0;
            s.node_area[i]      = 0;
            continue;
          }
        const double c = c0.empty () ? 0.0 : c0[i];
        const double A = s.node_area[i];
        const double u = (2 * s.mean_curvature[i] - c * A) / A;
        energy += 0.5 * kappa * u * u * A;
        s.mean_curvature[i] = u;
        s.node_area[i]      = -kappa * (0.5 * u * u + u * c);
      }
    // Hinges: ∂E/∂(ℓθ) = κ/2 (u_0 + u_1).
    for (std::size_t e = 0; e < hinges.hinge.size (); ++e)
      {
        const auto &[v0, v1, a, b] = hinges.hinge[e];
        const double w =
          0.5 * kappa * (s.mean_curvature[v0] + s.mean_curvature[v1]);
        if (w == 0)
          continue;
        const double l = s.length[e], theta = s.angle[e];
        const Vec3   edge = x[v1] - x[v0], unit = edge / l;
        // ∂ℓ: ±ê. ∂θ: −n̂/h at the opposite nodes (h = 2 A / ℓ), shared
        // between the edge nodes by where the opposite node projects onto
        // the edge.
        const unsigned int t1 = hinges.facet[e][0], t2 = hinges.facet[e][1];
        const Vec3   ga = s.facet_normal[t1] * (-0.5 * l / s.facet_area[t1]);
        const Vec3   gb = s.facet_normal[t2] * (-0.5 * l / s.facet_area[t2]);
        const double sa = (x[a] - x[v0]).dot (edge) / (l * l);
        const double sb = (x[b] - x[v0]).dot (edge) / (l * l);
        const Vec3   g1 = -(sa * ga + sb * gb);
        const Vec3   g0 = -((1 - sa) * ga + (1 - sb) * gb);
        f[v0] -= w * (l * g0 - theta * unit);
        f[v1] -= w * (l * g1 + theta * unit);
        f[a] -= w * l * ga;
        f[b] -= w * l * gb;
      }
    // Facets: ∂E/∂A_t = ⅓ Σ_{i ∈ t} ∂E/∂A_i; ∂A_t/∂x_i = ½ n̂ × (x_k − x_j).
    for (std::size_t t = 0; t < facets.size (); ++t)
      {
        const Facet &v = facets[t];
        const double d =
          (s.node_area[v[0]] + s.node_area[v[1]] + s.node_area[v[2]]) / 3;
        if (d == 0)
          continue;
        const Vec3 &n = s.facet_normal[t];
        for (int k = 0; k < 3; ++k)
          f[v[k]] -= 0.5 * d * n.cross (x[v[(k + 2) % 3]] - x[v[(k + 1) % 3]]);
      }
    return energy;
  }
} // namespace cello
