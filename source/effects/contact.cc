// Cell–cell contact: cells do not interpenetrate. Broad phase: the pairs
// of cells whose bounding boxes, grown by the contact distance δ, overlap
// (the step's shared CellPairList, O(N)). Narrow phase: every node of one cell
// against every facet of the other; the closest facet gives the distance, and
// the winding number of the other cell's surface says whether the node is
// inside (s = −distance) or outside (s = distance); n is the closest
// facet's outward normal. A
// documented repulsion, not a constraint: where s < δ the node is pushed
// out with F = k_contact (δ − s) n and the facet's nodes take −F in
// proportion to the barycentric weights of the closest point, so momentum
// is conserved. Node-against-facet catches what convex, coarse cells
// (icosahedra) do when they meet; an edge crossing an edge without a node
// entering is not seen, which is why the effect reports the largest
// penetration and the largest node step, and stops the run when a node
// steps more than δ at once (it may then jump a repulsion layer unseen).
// The narrow phase runs over the pairs in parallel; each thread range
// records its pushes and they are added in pair order, so a run is the
// same bit for bit on any number of threads.
#include <cello/base/exceptions.h>
#include <cello/base/threads.h>
#include <cello/cells/lanes.h>
#include <cello/effects/interface.h>
#include <cello/geometry/closest_point.h>
#include <cello/geometry/pseudo_normal.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>

namespace cello
{
  namespace
  {
    // A node pushed out of another cell: +force on the node, −weight ×
    // force on each node of the facet (global indices).
    struct Push
    {
      unsigned int node;
      unsigned int facet[3];
      double       weights[3];
      Vec3         force;
    };

    // What one range of pairs of the parallel narrow phase finds; a cache
    // line of its own, so that the threads do not share one.
    struct alignas (64) RangeWork
    {
      std::vector<Push>   pushes;
      std::vector<double> centre_d2; ///< scratch
      /// The lower cell of each touching pair, and per cell visit the
      /// deepest penetration of its nodes, in pair order.
      std::vector<unsigned int>                    touching;
      std::vector<std::pair<unsigned int, double>> deepest;
      double                                       penetration = 0;
    };

    // The spheres about the facets of the cells, a cell's facets from
    // facet_start[c] (a multiple of four) and padded to lanes of four:
    // centres by coordinate and radii, so that one node is measured
    // against four facets in one instruction stream. A padding facet has
    // its centre at infinity and radius 0: never nearest, never a
    // candidate.
    struct FacetSpheres
    {
      std::vector<double> x, y, z, radius;

      /// Room for @p n; the spheres are written as the cells' bounds are
      /// computed (facet_spheres_of_four_cells(), padding included).
      void
      resize (const std::size_t n)
      {
        x.resize (n);
        y.resize (n);
        z.resize (n);
        radius.resize (n);
      }
    };

    inline unsigned int
    padded (const std::size_t n_facets)
    {
      return unsigned ((n_facets + 3) / 4 * 4);
    }

    // The node kernels below on two lanes, what the baseline x86-64
    // target (SSE2) holds in a register, and without fused multiply–add:
    // the same arithmetic as the scalar (x − centre).squaredNorm (), in
    // facet order.
    typedef double       two_doubles __attribute__ ((vector_size (16)));
    typedef std::int64_t two_masks __attribute__ ((vector_size (16)));

    inline two_doubles
    load_two (const double *a)
    {
      two_doubles v;
      __builtin_memcpy (&v, a, sizeof v);
      return v;
    }

    // The squared distances from x to the centres of one cell's @p n facets
    // (padded to @p n_padded) into d2, and the first facet, in facet order,
    // whose centre is nearest (0 if none compares, as with a NaN).
    inline unsigned int
    nearest_facet_centre (const Vec3         &x,
                          const FacetSpheres &s,
                          const unsigned int  start,
                          const unsigned int  n,
                          const unsigned int  n_padded,
                          double             *d2)
    {
      const two_doubles px = two_doubles{} + x[0], py = two_doubles{} + x[1],
                        pz = two_doubles{} + x[2];
      const double *cx = s.x.data () + start, *cy = s.y.data () + start,
                   *cz = s.z.data () + start;
      two_doubles lowest =
        two_doubles{} + std::numeric_limits<double>::infinity ();
      for (unsigned int f = 0; f < n_padded; f += 2)
        {
          const two_doubles dx = px - load_two (cx + f),
                            dy = py - load_two (cy + f),
                            dz = pz - load_two (cz + f);
          const two_doubles d  = dx * dx + dy * dy + dz * dz;
          __builtin_memcpy (d2 + f, &d, sizeof d);
          lowest = d < lowest ? d : lowest;
        }
      const double m = std::min (lowest[0], lowest[1]);
      for (unsigned int f = 0; f < n; ++f)
        if (d2[f] == m)
          return f;
      return 0;
    }

    // Bit j: facet first + j (j < 64) may hold a point within @p upper of
    // the node: its sphere's distance |x − centre| − radius is not above
    // upper (d2: the squared distances to the centres).
    inline std::uint64_t
    candidate_facets (const double       *d2,
                      const FacetSpheres &s,
                      const unsigned int  start,
                      const unsigned int  first,
                      const unsigned int  n_padded,
                      const double        upper)
    {
      const two_doubles  u    = two_doubles{} + upper;
      const double      *r    = s.radius.data () + start;
      const unsigned int last = std::min (n_padded, first + 64);
      std::uint64_t      mask = 0;
      for (unsigned int f = first; f < last; f += 2)
        {
          const two_doubles reach = u + load_two (r + f);
          const two_masks   far   = load_two (d2 + f) > reach * reach;
          // A lane's comparison is −1 (true) or 0: + 1 makes a candidate 1.
          mask |= std::uint64_t (far[0] + 1) << (f - first);
          mask |= std::uint64_t (far[1] + 1) << (f - first + 1);
        }
      return mask;
    }

    // The sphere about each facet of four cells of one shape (x[l]: the
    // first node of cell l, start[l]: its facets in @p s): its centroid and
    // the radius that holds the facet, lane by lane (the square roots of
    // four cells in one instruction). On AVX2 machines the loader picks
    // the clone compiled for it; every cell goes through this kernel, so
    // its spheres do not depend on its block. The padding facets after a
    // cell's own are written too (at infinity, radius 0).
    __attribute__ ((target_clones ("arch=x86-64-v3", "default"))) void
    facet_spheres_of_four_cells (const Vec3 *const        *x,
                                 const std::vector<Facet> &facets,
                                 FacetSpheres             &s,
                                 const unsigned int       *start)
    {
      using lanes::L;
      using lanes::V;
      const L<4> three = lanes::splat<4> (3.0);
      for (unsigned int f = 0; f < facets.size (); ++f)
        {
          const V<4> A   = lanes::load<4> (x, facets[f][0]),
                     B   = lanes::load<4> (x, facets[f][1]),
                     C   = lanes::load<4> (x, facets[f][2]);
          const V<4> sum = A + B + C;
          const V<4> m   = {sum.x / three, sum.y / three, sum.z / three};
          const V<4> a = A - m, b = B - m, c = C - m;
          L<4>       r2 = lanes::dot (a, a), rb = lanes::dot (b, b),
               rc      = lanes::dot (c, c);
          r2           = r2 > rb ? r2 : rb;
          r2           = r2 > rc ? r2 : rc;
          const L<4> r = lanes::sqrt<4> (r2);
          for (int l = 0; l < 4; ++l)
            {
              s.x[start[l] + f]      = m.x[l];
              s.y[start[l] + f]      = m.y[l];
              s.z[start[l] + f]      = m.z[l];
              s.radius[start[l] + f] = r[l];
            }
        }
      constexpr double far = std::numeric_limits<double>::infinity ();
      for (int l = 0; l < 4; ++l)
        for (unsigned int f = unsigned (facets.size ());
             f < padded (facets.size ());
             ++f)
          {
            s.x[start[l] + f] = s.y[start[l] + f] = s.z[start[l] + f] = far;
            s.radius[start[l] + f]                                    = 0;
          }
    }


    // How far (in units of δ) a cell's nodes may move before the bounds of
    // its narrow phase are computed again.
    constexpr double kept_bounds_reach = 1.0;

    class Contact : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Stiffness",
                         "50",
                         Pattern::real (0),
                         "pN/µm",
                         "k_contact of the repulsion.");
        section.declare ("Distance",
                         "0.5",
                         Pattern::real (0),
                         "µm",
                         "δ: the repulsion starts when a node comes within δ "
                         "of another cell's surface.");
      }

      explicit Contact (const ParameterValues &section)
        : k (section.get_double ("Stiffness"))
        , delta (section.get_double ("Distance"))
      {
        if (!(delta > 0))
          section.fail ("Distance", "must be positive");
        // What a cell reports: running maxima (a daughter inherits her
        // mother's), and its touching pairs of the last step, made again
        // by the next step.
        cell_state.declare (penetration,
                            "max penetration per cell",
                            OnDivision::copy);
        cell_state.declare (largest_step,
                            "largest node step per cell",
                            OnDivision::copy);
        cell_state.declare (touching,
                            "touching pairs",
                            OnDivision::reset,
                            Checkpointed::no);
      }

      void
      initialize (Population &p) override
      {
        adjacency.clear ();
        for (const SurfaceMesh &shape : p.shapes)
          adjacency.push_back (compute_facet_adjacency (shape));
        touching.assign (p.n_cells (), 0);
        penetration.assign (p.n_cells (), 0.0);
        largest_step.assign (p.n_cells (), 0.0);
      }

      void
      add_forces (Population &p, const StepContext &context) override
      {
        CellPairList &list = context.pairs ? *context.pairs : own_pairs;
        if (!context.pairs)
          own_pairs.update (p);
        const auto &pairs = list.within (p, delta);
        box_lower         = &list.lower ();
        box_upper         = &list.upper ();
        // Two pinned cells (the clump) cannot be moved apart: skip them.
        pinned.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          pinned[c] = std::all_of (p.mobility.begin () + p.first_node[c],
                                   p.mobility.begin () + p.first_node[c + 1],
                                   [] (const double m) { return m == 0; });
        needed.assign (p.n_cells (), 0);
        active.clear ();
        for (const auto &pair : pairs)
          if (!(pinned[pair.first] && pinned[pair.second]))
            {
              needed[pair.first] = needed[pair.second] = 1;
              active.push_back (pair);
            }
        compute_bounds (p);
        // The narrow phase in parallel, each range of pairs into its own
        // list of pushes; the forces are then added range by range, so in
        // pair order whatever the number of threads.
        // ~950 ns a pair on one thread (10,000 packed aggregation cells,
        // 12,131 pairs).
        const double cost   = 950.0 * active.size ();
        const int    ranges = n_ranges_for (cost);
        work.resize (ranges);
        parallel_ranges (long (active.size ()),
                         ranges,
                         cost,
                         [&] (const int r, const long begin, const long end) {
                           RangeWork &w = work[r];
                           w.pushes.clear ();
                           w.touching.clear ();
                           w.deepest.clear ();
                           for (long q = begin; q < end; ++q)
                             {
                               const auto [a, b] = active[q];
                               bool touch = push_out_and_record (p, a, b, w);
                               touch =
                                 push_out_and_record (p, b, a, w) || touch;
                               if (touch)
                                 w.touching.push_back (a);
                             }
                         });
        touching.assign (p.n_cells (), 0);
        std::size_t n_pushes = 0;
        for (const RangeWork &w : work)
          {
            for (const unsigned int a : w.touching)
              ++touching[a];
            for (const auto &[c, depth] : w.deepest)
              penetration[c] = std::max (penetration[c], depth);
            n_pushes += w.pushes.size ();
          }
        add_pushes (p, n_pushes);
      }

      // The pushes into the forces, range by range and in each range in
      // order: on one thread in one pass, or on each thread over all of
      // them, adding only to the nodes of its own share of the node array
      // (by index). Either way each node receives its pushes in the same
      // order, so the forces are the same bits on any number of threads.
      void
      add_pushes (Population &p, const std::size_t n_pushes) const
      {
        Vec3 *const f = p.forces.data ();
        const long  n = p.n_nodes ();
        // ~7 ns a push on one thread (10,000 packed aggregation cells).
        serial_or_parts (
          7.0 * double (n_pushes),
          [&] {
            for (const RangeWork &w : work)
              for (const Push &push : w.pushes)
                {
                  f[push.node] += push.force;
                  for (int v = 0; v < 3; ++v)
                    f[push.facet[v]] -= push.weights[v] * push.force;
                }
          },
          [&] (const int part, const int parts) {
            const unsigned int lo = unsigned (n * part / parts),
                               hi = unsigned (n * (part + 1) / parts);
            const auto mine       = [lo, hi] (const unsigned int i) {
              return i - lo < hi - lo;
            };
            for (const RangeWork &w : work)
              for (const Push &push : w.pushes)
                {
                  if (mine (push.node))
                    f[push.node] += push.force;
                  for (int v = 0; v < 3; ++v)
                    if (mine (push.facet[v]))
                      f[push.facet[v]] -= push.weights[v] * push.force;
                }
          });
      }

      void
      after_step (Population &p, const StepContext &context) override
      {
        // The step just taken, per node (the velocities include the
        // imposed displacements). A node that moves more than δ in one step
        // can cross another cell's repulsion layer unseen: stop, saying so.
        // Squared steps against a slightly lowered square of the cell's
        // largest so far (kept per cell: what it reports wherever it goes);
        // the norm only for a candidate. Each cell on its own in parallel
        // (~1 ns a node on one thread); the first node beyond δ of the
        // first such cell then stops the run.
        const double dt2 = context.dt * context.dt;
        too_far.assign (p.n_cells (), 0);
        parallel_for (p.n_cells (), 1.0 * p.n_nodes (), [&] (const long cell) {
          double &largest  = largest_step[cell];
          double  largest2 = largest * largest * (1 - 1e-12);
          for (unsigned int i = p.first_node[cell]; i < p.first_node[cell + 1];
               ++i)
            {
              const double step2 = p.velocities[i].squaredNorm () * dt2;
              if (step2 < largest2)
                continue;
              const double step = p.velocities[i].norm () * context.dt;
              largest           = std::max (largest, step);
              largest2          = largest * largest * (1 - 1e-12);
              if (step > delta)
                too_far[cell] = 1;
            }
        });
        const auto first = std::find (too_far.begin (), too_far.end (), 1);
        if (first == too_far.end ())
          return;
        const unsigned int cell = unsigned (first - too_far.begin ());
        for (unsigned int i = p.first_node[cell]; i < p.first_node[cell + 1];
             ++i)
          {
            const double step = p.velocities[i].norm () * context.dt;
            if (step > delta)
              fail_on_step (p, context, cell, i, step);
          }
      }

      [[noreturn]] void
      fail_on_step (const Population  &p,
                    const StepContext &context,
                    const unsigned int cell,
                    const unsigned int i,
                    const double       step) const
      {
        std::ostringstream message;
        message << located (context) << ": node " << i - p.first_node[cell]
                << " of cell " << p.id[cell] << " moved " << step
                << " µm, more than Contact/Distance = " << delta
                << " µm, so contacts can be missed; shorten Scene/Time step";
        throw RunError (message.str ());
      }

      double
      stiffness (const Population &) const override
      {
        // A node against a facet, and a facet node against up to a few
        // nodes: a Gershgorin bound of a few k.
        return 4 * k;
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &pairs   = t.sum ("contact_pairs");
        Tally::Column &deepest = t.maximum ("contact_max_penetration");
        Tally::Column &largest = t.maximum ("contact_largest_node_step");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            {
              pairs.add (double (touching[c]));
              deepest.add (penetration[c]);
              largest.add (largest_step[c]);
            }
        t.value ("contact_distance", delta);
      }

      // Pairs within the margin must be on the rank of either cell.
      bool
      distributes () const override
      {
        return true;
      }

      double
      interaction_range () const override
      {
        return delta;
      }

      std::string
      interaction_range_entry () const override
      {
        return "Contact/Distance";
      }

      // A pair pushes the nodes of each cell that lie within δ of the
      // other: about 2 δ / size of a cell's nodes.
      double
      pushes_per_cell_pair (const unsigned int nodes,
                            const double       size) const override
      {
        return 2.0 * double (nodes) * std::min (1.0, 2 * delta / size);
      }

      // The running maxima and the touching pairs of the last step travel
      // with the cell (cell_state); the bounds' layout follows the cells.
      void
      begin_cells (Population &p) override
      {
        Effect::begin_cells (p);
        facet_start.clear ();
      }

    private:
      // Per cell in a pair this step: a bounding sphere, and per facet its
      // centroid and the radius of the sphere about it that holds the facet.
      // They prune the narrow phase without changing its result (below).
      // Computing them is most of a node's cost outside the narrow phase,
      // so they are kept while the cell's nodes stay within
      // kept_bounds_reach × δ of where they were computed, their radii
      // grown by that distance (slack): every point of a facet is then
      // still inside its sphere, as the pruning needs, and the forces are
      // the same bit for bit.
      void
      compute_bounds (const Population &p)
      {
        constexpr unsigned int unset =
          std::numeric_limits<unsigned int>::max ();
        centre.resize (p.n_cells ());
        radius.resize (p.n_cells ());
        slack.resize (p.n_cells ());
        if (facet_start.size () != p.n_cells () + 1 ||
            reference.size () != p.n_nodes ())
          {
            facet_start.resize (p.n_cells () + 1);
            facet_start[0] = 0;
            for (unsigned int c = 0; c < p.n_cells (); ++c)
              facet_start[c + 1] =
                facet_start[c] + padded (p.facets_of (c).size ());
            spheres.resize (facet_start.back ());
            reference.resize (p.n_nodes ());
            computed_for.assign (p.n_cells (), {unset, unset});
          }
        const double limit2 =
          (kept_bounds_reach * delta) * (kept_bounds_reach * delta);
        // Blocks of four cells of one shape with a cell in a pair; ~5 ns
        // a node on one thread where they are computed, ~1 where kept.
        lanes::blocks_of_four (p.shape, block_first);
        parallel_for (
          long (block_first.size () - 1),
          2.0 * p.n_nodes (),
          [&] (const long block) {
            const unsigned int first = block_first[block],
                               w     = block_first[block + 1] - first;
            bool any = false, keep = true;
            for (unsigned int c = first; c < first + w; ++c)
              if (needed[c])
                {
                  any = true;
                  if (computed_for[c] !=
                      std::make_pair (p.first_node[c], p.shape[c]))
                    {
                      keep = false;
                      break;
                    }
                  double d2 = 0;
                  for (unsigned int i = p.first_node[c];
                       i < p.first_node[c + 1];
                       ++i)
                    d2 =
                      std::max (d2,
                                (p.positions[i] - reference[i]).squaredNorm ());
                  if (!(d2 <= limit2))
                    {
                      keep = false;
                      break;
                    }
                  // Above the rounding of the distance.
                  slack[c] = std::sqrt (d2) * (1 + 1e-12);
                }
            if (!any || keep)
              return;
            for (unsigned int c = first; c < first + w; ++c)
              {
                const Vec3 middle = 0.5 * ((*box_lower)[c] + (*box_upper)[c]);
                double     r2     = 0;
                for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1];
                     ++i)
                  {
                    r2 =
                      std::max (r2, (p.positions[i] - middle).squaredNorm ());
                    reference[i] = p.positions[i];
                  }
                centre[c]       = middle;
                radius[c]       = std::sqrt (r2);
                slack[c]        = 0;
                computed_for[c] = {p.first_node[c], p.shape[c]};
              }
            // A block of fewer than four is padded with its first cell:
            // those lanes write the first cell's spheres once more.
            const Vec3  *x[4];
            unsigned int start[4];
            for (unsigned int l = 0; l < 4; ++l)
              {
                const unsigned int c = first + (l < w ? l : 0);
                x[l]                 = p.positions.data () + p.first_node[c];
                start[l]             = facet_start[c];
              }
            facet_spheres_of_four_cells (x,
                                         p.facets_of (first),
                                         spheres,
                                         start);
          });
      }

      // push_nodes_out(), recording how deep a's nodes were.
      bool
      push_out_and_record (const Population  &p,
                           const unsigned int a,
                           const unsigned int b,
                           RangeWork         &w) const
      {
        w.penetration    = 0;
        const bool touch = push_nodes_out (p, a, b, w);
        if (w.penetration > 0)
          w.deepest.emplace_back (a, w.penetration);
        return touch;
      }

      // Nodes of cell a against the facets of cell b, the pushes into
      // @p w; true if any is within δ.
      bool
      push_nodes_out (const Population  &p,
                      const unsigned int a,
                      const unsigned int b,
                      RangeWork         &w) const
      {
        const auto        &facets   = p.facets_of (b);
        const unsigned int base     = p.first_node[b];
        const unsigned int start    = facet_start[b];
        const unsigned int n_facets = unsigned (facets.size ());
        const unsigned int n_padded = facet_start[b + 1] - start;
        w.centre_d2.resize (n_padded);
        double *const centre_d2 = w.centre_d2.data ();
        bool          touch     = false;
        for (unsigned int i = p.first_node[a]; i < p.first_node[a + 1]; ++i)
          {
            const Vec3 &x = p.positions[i];
            // Quick reject: farther than δ from b's box or from the sphere
            // about it (b's whole surface is inside both).
            if (((x.array () < (*box_lower)[b].array () - delta) ||
                 (x.array () > (*box_upper)[b].array () + delta))
                  .any ())
              continue;
            const double reach = radius[b] + slack[b] + delta;
            if ((x - centre[b]).squaredNorm () > reach * reach)
              continue;
            // The closest facet, first in facet order among ties, as the
            // plain search over all facets finds it; facets that cannot be
            // closer than the facet with the nearest centroid (their
            // sphere's distance exceeds that facet's distance) are skipped.
            const unsigned int nearest_centre =
              nearest_facet_centre (x,
                                    spheres,
                                    start,
                                    n_facets,
                                    n_padded,
                                    centre_d2);
            const auto        &u = facets[nearest_centre];
            const ClosestPoint first =
              closest_point_on_triangle (x,
                                         p.positions[base + u[0]],
                                         p.positions[base + u[1]],
                                         p.positions[base + u[2]]);
            // With a margin far above rounding (coordinates in µm), so that
            // no facet tied with the closest is skipped.
            const double upper = (x - first.point).norm () * (1 + 1e-12) + 1e-9;
            // A facet's sphere, grown by how far its nodes have moved since.
            const double reach_facets = upper + slack[b];
            double       best         = std::numeric_limits<double>::max ();
            ClosestPoint closest{Vec3::Zero (), {0, 0, 0}};
            unsigned int best_facet = 0;
            for (unsigned int chunk = 0; chunk < n_padded; chunk += 64)
              // Only the facets whose sphere comes within upper:
              // |x − centre| − radius > upper means no point of f is nearer.
              for (std::uint64_t candidates = candidate_facets (centre_d2,
                                                                spheres,
                                                                start,
                                                                chunk,
                                                                n_padded,
                                                                reach_facets);
                   candidates != 0;
                   candidates &= candidates - 1)
                {
                  const unsigned int f =
                    chunk + unsigned (__builtin_ctzll (candidates));
                  const auto        &t = facets[f];
                  const ClosestPoint q =
                    f == nearest_centre
                      ? first
                      : closest_point_on_triangle (x,
                                                   p.positions[base + t[0]],
                                                   p.positions[base + t[1]],
                                                   p.positions[base + t[2]]);
                  const double d = (x - q.point).squaredNorm ();
                  if (d < best)
                    {
                      best       = d;
                      closest    = q;
                      best_facet = f;
                    }
                }
            const auto &t = facets[best_facet];
            const Vec3 &A = p.positions[base + t[0]],
                       &B = p.positions[base + t[1]],
                       &C = p.positions[base + t[2]];
            // The side: where the closest point lies inside a facet, x − q
            // is along that facet's normal and its sign says it, for any
            // closed surface. On an edge or a vertex the normal of one facet
            // can lie (edges sharper than 90°): the angle-weighted
            // pseudo-normal of the edge or vertex decides (exact for the
            // closest point, geometry/pseudo_normal.h), needed only inside
            // b's box (outside it a node is outside b).
            const Vec3 n        = (B - A).cross (C - A).normalized ();
            const bool on_facet = closest.weights[0] > 0 &&
                                  closest.weights[1] > 0 &&
                                  closest.weights[2] > 0;
            const double distance = std::sqrt (best);
            bool         inside   = false;
            if (on_facet)
              inside = (x - closest.point).dot (n) < 0;
            else if ((x.array () >= (*box_lower)[b].array ()).all () &&
                     (x.array () <= (*box_upper)[b].array ()).all ())
              inside = is_inside_by_pseudo_normal (x,
                                                   closest.point,
                                                   closest.weights,
                                                   best_facet,
                                                   p.positions,
                                                   base,
                                                   facets,
                                                   adjacency[p.shape[b]]);
            const double s = inside ? -distance : distance;
            if (s >= delta)
              continue;
            touch         = true;
            w.penetration = std::max (w.penetration, -s);
            w.pushes.push_back (
              {i,
               {base + t[0], base + t[1], base + t[2]},
               {closest.weights[0], closest.weights[1], closest.weights[2]},
               k * (delta - s) * n});
          }
        return touch;
      }

      const double                    k, delta;
      CellPairList                    own_pairs; ///< outside the time loop
      const std::vector<Vec3>        *box_lower = nullptr, *box_upper = nullptr;
      std::vector<CellPairList::Pair> active; ///< pairs not both pinned
      std::vector<RangeWork>          work;   ///< per thread range
      std::vector<char>               pinned, needed;
      std::vector<char>   too_far; ///< per cell: a node stepped beyond δ
      std::vector<Vec3>   centre;
      std::vector<double> radius, slack;
      FacetSpheres        spheres;
      /// Where the nodes were when their cell's bounds were computed, and
      /// for which cell (first node, shape) they were.
      std::vector<Vec3>                                  reference;
      std::vector<std::pair<unsigned int, unsigned int>> computed_for;
      std::vector<unsigned int>   facet_start; ///< per cell, in spheres
      std::vector<unsigned int>   block_first; ///< blocks of four
      std::vector<FacetAdjacency> adjacency;   ///< per shape
      /// Per cell: touching pairs it is the lower cell of (last forces),
      /// the deepest penetration of its nodes and their largest step.
      std::vector<unsigned int> touching;
      std::vector<double>       penetration, largest_step;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Contact,
                         "contact",
                         "Contact",
                         "cells repel where a node comes within a contact "
                         "distance of another cell's surface")
} // namespace cello
