#include <cello/base/threads.h>
#include <cello/cells/lanes.h>
#include <cello/scenes/step_guard.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cello
{
  namespace
  {
    Vec3
    doubled_area_vector (const Vec3 *x, const Facet &f)
    {
      return (x[f[1]] - x[f[0]]).cross (x[f[2]] - x[f[0]]);
    }

    // check() for four cells of one shape at once (x[l]: the first node
    // of cell l), lane by lane: true if no facet of any has collapsed and
    // each has a positive volume. On AVX2 machines the loader picks the
    // clone compiled for it; at the very threshold its rounding may
    // differ from describe()'s, which then finds nothing and the step
    // passes, as it would have.
    __attribute__ ((target_clones ("arch=x86-64-v3", "default"))) bool
    four_cells_sound (const Vec3 *const         *x,
                      const std::vector<Facet>  &facets,
                      const std::vector<double> &threshold)
    {
      using lanes::L;
      using lanes::V;
      L<4> volume6 = lanes::splat<4> (0.0);
      bool large   = true;
      for (std::size_t f = 0; f < facets.size (); ++f)
        {
          const V<4> A     = lanes::load<4> (x, facets[f][0]),
                     B     = lanes::load<4> (x, facets[f][1]),
                     C     = lanes::load<4> (x, facets[f][2]);
          const V<4> n     = lanes::cross (B - A, C - A);
          const L<4> area2 = lanes::dot (n, n);
          for (int l = 0; l < 4; ++l)
            large = large && area2[l] > threshold[f];
          volume6 += lanes::dot (A, n);
        }
      for (int l = 0; l < 4; ++l)
        large = large && volume6[l] > 0;
      return large;
    }
  } // namespace


  StepGuard::StepGuard (const Population &population)
  {
    const double ratio2 = collapsed_area_ratio * collapsed_area_ratio;
    for (const SurfaceMesh &shape : population.shapes)
      {
        std::vector<double> threshold;
        for (const Facet &f : shape.facets)
          threshold.push_back (
            ratio2 *
            doubled_area_vector (shape.vertices.data (), f).squaredNorm ());
        collapse_threshold.push_back (std::move (threshold));
      }
  }


  void
  StepGuard::remember (const Population   &population,
                       const unsigned long step,
                       const double        time)
  {
    good_positions.resize (population.n_nodes ());
    good_velocities.resize (population.n_nodes ());
    const Vec3 *x = population.positions.data (),
               *v = population.velocities.data ();
    Vec3 *gx = good_positions.data (), *gv = good_velocities.data ();
    parallel_over_nodes (population.n_nodes (),
                         1.0,
                         [=] (const long begin, const long end) {
                           std::copy (x + begin, x + end, gx + begin);
                           std::copy (v + begin, v + end, gv + begin);
                         });
    good_step = step;
    good_time = time;
  }


  std::string
  StepGuard::check_forces (const Population          &p,
                           const std::vector<double> &field_values) const
  {
    // As in check(): one sum per array.
    double sum = 0;
    for (unsigned int i = 0; i < p.n_nodes (); ++i)
      sum += p.forces[i].sum ();
    for (const double c : field_values)
      sum += c;
    return std::isfinite (sum) ? std::string () : describe (p, field_values);
  }


  std::string
  StepGuard::check (const Population          &p,
                    const std::vector<double> &field_values) const
  {
    // Sums of finite numbers are finite: one reduction per array, no
    // branch per node (an overflow of the sum would only make the guard
    // look closer). Forces and field values were checked before the
    // integration (check_forces) and have not changed since. Blocks of
    // four cells of one shape, a short one padded with its first cell,
    // each with a flag of its own (in parallel where that pays: at
    // 100,000 cells the guard is a tenth of the step).
    lanes::blocks_of_four (p.shape, block_first);
    const long blocks = long (block_first.size ()) - 1;
    block_sound.assign (blocks, 1);
    // ~4 ns a node on one thread.
    parallel_for (blocks, 4.0 * p.n_nodes (), [&] (const long b) {
      const unsigned int first = block_first[b], w = block_first[b + 1] - first;
      double             sum = 0;
      for (unsigned int i = p.first_node[first]; i < p.first_node[first + w];
           ++i)
        sum += p.positions[i].sum () + p.velocities[i].sum ();
      const Vec3 *x[4];
      for (unsigned int l = 0; l < 4; ++l)
        x[l] = &p.positions[p.first_node[first + (l < w ? l : 0)]];
      block_sound[b] = std::isfinite (sum) &&
                       four_cells_sound (x,
                                         p.facets_of (first),
                                         collapse_threshold[p.shape[first]]);
    });
    const bool ok = std::all_of (block_sound.begin (),
                                 block_sound.end (),
                                 [] (const char sound) { return sound; });
    return ok ? std::string () : describe (p, field_values);
  }


  std::string
  StepGuard::describe (const Population          &p,
                       const std::vector<double> &field_values) const
  {
    std::ostringstream message;
    message.precision (3);
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
        {
          const char *what =
            !p.forces[i].allFinite ()       ? "force"
            : !p.positions[i].allFinite ()  ? "position"
            : !p.velocities[i].allFinite () ? "velocity"
            : (i < field_values.size () && !std::isfinite (field_values[i]))
              ? "field value"
              : nullptr;
          if (what != nullptr)
            {
              message << "node " << i - p.first_node[c] << " of cell "
                      << p.id[c] << " has a non-finite " << what;
              return message.str ();
            }
        }
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      {
        const Vec3               *x      = &p.positions[p.first_node[c]];
        const std::vector<Facet> &facets = p.facets_of (c);
        double                    volume = 0;
        for (std::size_t f = 0; f < facets.size (); ++f)
          {
            const Vec3   n = doubled_area_vector (x, facets[f]);
            const double ratio =
              std::sqrt (n.squaredNorm () / collapse_threshold[p.shape[c]][f]) *
              collapsed_area_ratio;
            if (!(n.squaredNorm () > collapse_threshold[p.shape[c]][f]))
              {
                message << "facet " << f << " (nodes " << facets[f][0] << ", "
                        << facets[f][1] << ", " << facets[f][2] << ") of cell "
                        << p.id[c] << " has collapsed to " << ratio
                        << " of its rest area (limit " << collapsed_area_ratio
                        << ")";
                return message.str ();
              }
            volume += x[facets[f][0]].dot (n) / 6;
          }
        if (!(volume > 0))
          {
            message << "cell " << p.id[c] << " has turned inside out (volume "
                    << volume << " µm³)";
            return message.str ();
          }
      }
    return "a non-finite value that no node shows (the sum overflowed)";
  }
} // namespace cello
