// Exact incompressibility of every cell (Promayon et al. 2003, §2.2.4), a
// constraint imposed as displacements: after the unconstrained step the
// nodes move by Δx_i = λ w_i ∇_i V, with w_i the node's mobility (1/m, 0
// when fixed), and the scalar λ solves V(x + λ W ∇V) = V_0 to round-off.
// V is a cubic in λ whose coefficients one pass over the facets gives, so
// the solve is a scalar Newton iteration on that cubic. A node that a
// contact constraint holds (the substrate) moves only perpendicular to the
// held direction. Whether the volume is then exact is checked by the next
// pass over the constraints, which the time loop repeats until every
// constraint is met.
#include <cello/base/exceptions.h>
#include <cello/base/threads.h>
#include <cello/cells/lanes.h>
#include <cello/effects/cell_projections.h>
#include <cello/effects/interface.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cello
{
  namespace
  {
    using lanes::L;
    using lanes::V;

    // Four cells of one shape (n nodes, facets): their pointers, what
    // they should hold, and which lanes are cells (the others pad a block
    // of fewer than four and are neither read for results nor written).
    struct FourCells
    {
      Vec3         *x[4];
      const double *mobility[4];
      const Vec3   *held[4];
      double        rest_volume[4];
      bool          real[4];
    };

    // The volume projection (the file's head) for four cells at once,
    // lane by lane: each cell's volume, and for those off it the
    // gradient, the direction, the cubic's coefficients and, per cell, the
    // Newton solve and the move. initial_error[l]: the relative error
    // found; cannot[l]: off its volume with every node fixed or held.
    // y, g, d: scratch of n lanes each. On AVX2 machines the loader picks
    // the clone compiled for it (fused multiply-adds: a cell's numbers are
    // those of this kernel on any grouping, any thread and any rank).
    __attribute__ ((target_clones ("arch=x86-64-v3", "default"))) void
    project_four_cells (const FourCells          &cells,
                        const std::vector<Facet> &facets,
                        const unsigned int        n,
                        const double              tolerance,
                        const unsigned int        max_iterations,
                        V<4>                     *y,
                        V<4>                     *g,
                        V<4>                     *d,
                        double                   *initial_error,
                        bool                     *cannot)
    {
      // The nodes relative to each cell's first (against cancellation far
      // from the origin), and six times the volumes.
      const V<4> o = lanes::load<4> (cells.x, 0);
      for (unsigned int i = 0; i < n; ++i)
        y[i] = lanes::load<4> (cells.x, i) - o;
      L<4> six_volume = lanes::splat<4> (0.0);
      for (const Facet &f : facets)
        six_volume += lanes::dot (y[f[0]], lanes::cross (y[f[1]], y[f[2]]));
      bool any = false;
      bool off[4];
      for (int l = 0; l < 4; ++l)
        {
          const double V0    = cells.rest_volume[l];
          const double error = six_volume[l] / 6 - V0;
          initial_error[l]   = std::abs (error) / V0;
          cannot[l]          = false;
          off[l] = cells.real[l] && std::abs (error) > tolerance * V0;
          any    = any || off[l];
        }
      if (!any)
        return;
      // ∇V (times 6), the direction d = w ∇V less its part along a held
      // direction, and ∇V · d.
      for (unsigned int i = 0; i < n; ++i)
        g[i] = {lanes::splat<4> (0.0),
                lanes::splat<4> (0.0),
                lanes::splat<4> (0.0)};
      for (const Facet &f : facets)
        {
          const V<4> &a = y[f[0]], &b = y[f[1]], &c = y[f[2]];
          g[f[0]] = g[f[0]] + lanes::cross (b, c);
          g[f[1]] = g[f[1]] + lanes::cross (c, a);
          g[f[2]] = g[f[2]] + lanes::cross (a, b);
        }
      const L<4> sixth = lanes::splat<4> (1.0 / 6.0);
      L<4>       slope = lanes::splat<4> (0.0);
      for (unsigned int i = 0; i < n; ++i)
        {
          g[i] = sixth * g[i];
          L<4> w;
          V<4> h;
          for (int l = 0; l < 4; ++l)
            {
              w[l]   = cells.mobility[l][i];
              h.x[l] = cells.held[l][i][0];
              h.y[l] = cells.held[l][i][1];
              h.z[l] = cells.held[l][i][2];
            }
          V<4> di = w * g[i];
          di      = di - lanes::dot (di, h) * h;
          d[i]    = di;
          slope += lanes::dot (g[i], di);
        }
      // Along x + λ d, 6 V(λ) = c0 + c1 λ + c2 λ² + c3 λ³.
      L<4> c2 = lanes::splat<4> (0.0), c3 = lanes::splat<4> (0.0);
      for (const Facet &f : facets)
        {
          const V<4> &A = y[f[0]], &B = y[f[1]], &C = y[f[2]];
          const V<4> &a = d[f[0]], &b = d[f[1]], &e = d[f[2]];
          const V<4>  bxe = lanes::cross (b, e);
          c2 += lanes::dot (a, lanes::cross (b, C) + lanes::cross (B, e)) +
                lanes::dot (A, bxe);
          c3 += lanes::dot (a, bxe);
        }
      for (int l = 0; l < 4; ++l)
        {
          if (!off[l])
            continue;
          if (!(std::abs (slope[l]) > 0))
            {
              cannot[l] = true;
              continue;
            }
          const double c0 = six_volume[l], c1 = 6 * slope[l];
          const double target = 6 * cells.rest_volume[l];
          double       lambda = 0;
          for (unsigned int it = 0; it < max_iterations; ++it)
            {
              const double residual =
                c0 + lambda * (c1 + lambda * (c2[l] + lambda * c3[l])) - target;
              const double derivative =
                c1 + lambda * (2 * c2[l] + 3 * lambda * c3[l]);
              const double step = residual / derivative;
              lambda -= step;
              if (std::abs (step) <= 1e-16 * std::abs (lambda))
                break;
            }
          Vec3 *x = cells.x[l];
          for (unsigned int i = 0; i < n; ++i)
            x[i] += lambda * Vec3 (d[i].x[l], d[i].y[l], d[i].z[l]);
        }
    }


    class Incompressibility : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Tolerance",
                         "1e-14",
                         Pattern::real (0, 1e-3),
                         "",
                         "Relative volume error |V − V0| / V0 below which a "
                         "cell is left as it is.");
      }

      explicit Incompressibility (const ParameterValues &section)
        : tolerance (section.get_double ("Tolerance"))
      {
        // The volume a cell keeps travels with it; initialize() makes it
        // again on a restart, and daughters share it by their volumes.
        cell_state.declare (rest_volume,
                            "rest volume",
                            OnDivision::split,
                            Checkpointed::no);
      }

      void
      initialize (Population &p) override
      {
        rest_volume.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          rest_volume[c] = p.volume (c);
      }

      bool
      is_constraint () const override
      {
        return true;
      }

      // After the constraints that hold nodes (substrate, fixed nodes), so
      // that it moves held nodes only along what holds them.
      int
      constraint_order () const override
      {
        return 1;
      }

      // Blocks of up to four consecutive cells of one shape, in parallel;
      // every cell goes through the four-lane kernel (a block of fewer is
      // padded), so its numbers do not depend on the block it is in. The
      // largest error leaves out ghosts (their owner reports them); a cell
      // that cannot be corrected stops the run, the lowest such cell
      // whatever the number of threads.
      double
      impose (Population &p, const StepContext &context) override
      {
        lanes::blocks_of_four (p.shape, block_first);
        cell_error.assign (p.n_cells (), 0.0);
        failed.assign (block_first.size () - 1, -1);
        // ~25 ns a node and pass on one thread (10,000 packed
        // aggregation cells).
        parallel_for (long (block_first.size () - 1),
                      25.0 * p.n_nodes (),
                      [&] (const long b) { failed[b] = project_block (p, b); });
        for (const long c : failed)
          if (c >= 0)
            fail_on_cell (p, unsigned (c), context);
        double worst = 0;
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            worst = std::max (worst, cell_error[c]);
        return worst;
      }

      // The rest volume travels with the cell (cell_state).
      bool
      distributes () const override
      {
        return true;
      }

      void
      begin_cells (Population &p) override
      {
        Effect::begin_cells (p);
        cell_error.clear ();
      }

      std::string
      worst_place () const override
      {
        return worst_cell (cell_error, "volume");
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &worst = t.maximum ("max_relative_volume_error");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            worst.add (std::abs (p.volume (c) - rest_volume[c]) /
                       rest_volume[c]);
      }

    private:
      std::vector<double> cell_error; ///< of the last pass, per cell

      // Block b (cells block_first[b] … block_first[b + 1] − 1); the
      // lowest of its cells that cannot be corrected, or −1.
      long
      project_block (Population &p, const long b)
      {
        const unsigned int first = block_first[b],
                           w     = block_first[b + 1] - first;
        const unsigned int n = p.first_node[first + 1] - p.first_node[first];
        thread_local std::vector<V<4>> y, g, d;
        y.resize (n);
        g.resize (n);
        d.resize (n);
        FourCells cells;
        for (unsigned int l = 0; l < 4; ++l)
          {
            const unsigned int c = first + (l < w ? l : 0);
            const unsigned int i = p.first_node[c];
            cells.x[l]           = p.positions.data () + i;
            cells.mobility[l]    = p.mobility.data () + i;
            cells.held[l]        = p.held_direction.data () + i;
            cells.rest_volume[l] = rest_volume[c];
            cells.real[l]        = l < w;
          }
        double error[4];
        bool   cannot[4];
        project_four_cells (cells,
                            p.facets_of (first),
                            n,
                            tolerance,
                            max_iterations,
                            y.data (),
                            g.data (),
                            d.data (),
                            error,
                            cannot);
        long failed_cell = -1;
        for (unsigned int l = 0; l < w; ++l)
          {
            cell_error[first + l] = error[l];
            if (cannot[l] && failed_cell < 0)
              failed_cell = first + l;
          }
        return failed_cell;
      }

      [[noreturn]] void
      fail_on_cell (const Population  &p,
                    const unsigned int c,
                    const StepContext &context) const
      {
        std::ostringstream message;
        message << located (context) << ": the volume of cell " << p.id[c]
                << " is off by " << cell_error[c]
                << " (relative) and cannot be corrected: all its nodes are "
                   "fixed or held";
        throw RunError (message.str ());
      }

      const double tolerance;
      // Newton steps on the scalar cubic; it converges in a handful.
      static constexpr unsigned int max_iterations = 50;
      std::vector<double>           rest_volume;
      std::vector<unsigned int>     block_first; ///< of this pass
      std::vector<long>             failed;      ///< per block
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Incompressibility,
                         "incompressibility",
                         "Incompressibility",
                         "exact volume of every cell, imposed as displacements")
} // namespace cello
