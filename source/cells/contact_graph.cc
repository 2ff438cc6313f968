#include <cello/cells/contact_graph.h>
#include <cello/geometry/closest_point.h>

#include <algorithm>

namespace cello
{
  void
  ContactGraph::find (const Population        &p,
                      const double             gap,
                      const std::vector<char> &included,
                      std::vector<Edge>       &edges)
  {
    edges.clear ();
    finder.find (p, gap, candidates);
    for (const auto &[a, b] : candidates)
      {
        if (!included.empty () && !(included[a] && included[b]))
          continue;
        if (node_near (p, a, b, gap) || node_near (p, b, a, gap))
          edges.emplace_back (a, b);
      }
    std::sort (edges.begin (), edges.end ());
  }


  // A node of a within gap of b's surface. A node inside b is also within
  // gap of it unless it is deeper than gap, which the contact effect
  // prevents (its repulsion starts at its own distance δ).
  bool
  ContactGraph::node_near (const Population  &p,
                           const unsigned int a,
                           const unsigned int b,
                           const double       gap) const
  {
    const auto        &facets = p.facets_of (b);
    const unsigned int base   = p.first_node[b];
    const double       gap2   = gap * gap;
    const Vec3         lower  = finder.lower[b].array () - gap;
    const Vec3         upper  = finder.upper[b].array () + gap;
    for (unsigned int i = p.first_node[a]; i < p.first_node[a + 1]; ++i)
      {
        const Vec3 &x = p.positions[i];
        if ((x.array () < lower.array ()).any () ||
            (x.array () > upper.array ()).any ())
          continue;
        for (const Facet &t : facets)
          {
            const ClosestPoint q =
              closest_point_on_triangle (x,
                                         p.positions[base + t[0]],
                                         p.positions[base + t[1]],
                                         p.positions[base + t[2]]);
            if ((x - q.point).squaredNorm () <= gap2)
              return true;
          }
      }
    return false;
  }
} // namespace cello
