// Cells distributed over MPI ranks (scenes/cell_distribution.h): the
// distribution made, its update and gather, the ghosts' refresh and the
// traffic; a rebuild's phases are in cell_distribution_rebuild.cc.
#include <cello/base/exceptions.h>
#include <cello/base/mpi.h>
#include <cello/cells/cell_pairs.h>
#include <cello/scenes/cell_distribution.h>

#include <mpi.h>

#include <algorithm>
#include <stdexcept>

namespace cello
{
  namespace
  {
    constexpr int refresh_tag = 7101;
  } // namespace


  void
  reduce_over_ranks (Tally &tally)
  {
    Tally::Parts parts = tally.parts ();
    reduce_over_ranks (parts.limbs, Reduction::sum);
    reduce_over_ranks (parts.specials, Reduction::sum);
    reduce_over_ranks (parts.maxima, Reduction::max);
    parts.edges = gather_over_ranks (parts.edges);
    tally.set_parts (parts);
  }


  CellDistribution::CellDistribution (
    Population                                 &population,
    const std::vector<std::unique_ptr<Effect>> &effects,
    const std::string                          &not_allowed,
    const double                                observed_range,
    const bool                                  in_blocks)
    : population (population)
    , effects (effects)
  {
    rank = mpi_rank ();
    size = mpi_ranks ();
    if (size == 1)
      return;
    reason = not_allowed;
    for (const auto &effect : effects)
      range = std::max (range, effect->interaction_range ());
    range     = std::max (range, observed_range);
    is_active = reason.empty ();
    if (in_blocks && !is_active)
      throw std::logic_error ("cells built in blocks cannot stay replicated: " +
                              reason);
    if (in_blocks)
      state = State::blocks;
    // The ghost layer is range + skin wide; the skin sets how far cells
    // may move between rebuilds (half of it, per box face).
    double extent = 0;
    for (unsigned int c = 0; c < population.n_cells (); ++c)
      {
        Vec3 lo = population.positions[population.first_node[c]], hi = lo;
        for (unsigned int i = population.first_node[c];
             i < population.first_node[c + 1];
             ++i)
          {
            lo = lo.cwiseMin (population.positions[i]);
            hi = hi.cwiseMax (population.positions[i]);
          }
        extent = std::max (extent, (hi - lo).maxCoeff ());
      }
    // In blocks, the largest over all the cells.
    if (in_blocks)
      extent = max_over_ranks (extent);
    skin = range > 0 ? 0.5 * range : 0.25 * extent;
  }


  unsigned long
  CellDistribution::migrations () const
  {
    unsigned long total = migrated;
    if (is_active)
      total = sum_over_ranks (total);
    return total;
  }


  CellDistribution::Traffic
  CellDistribution::traffic () const
  {
    double sums[2] = {ghosts_after_rebuilds, refresh_bytes};
    if (is_active)
      reduce_over_ranks (sums, 2, Reduction::sum);
    Traffic t;
    if (distributing_rebuilds > 0)
      t.ghosts_per_rank = sums[0] / double (distributing_rebuilds) / size;
    if (refreshes > 0)
      t.refresh_bytes = sums[1] / double (refreshes);
    if (distributing_rebuilds > 0)
      t.largest_part = largest_parts / double (distributing_rebuilds);
    return t;
  }


  unsigned int
  CellDistribution::n_ghosts () const
  {
    unsigned int n = 0;
    for (const unsigned char o : population.owned)
      n += o == 0;
    return n;
  }


  bool
  CellDistribution::update (const Extras &extras)
  {
    if (!is_active)
      return false;
    int moved = state != State::distributed;
    if (!moved)
      {
        compute_cell_boxes (population, lower, upper);
        const double half_skin = 0.5 * skin;
        for (unsigned int c = 0, k = 0; c < population.n_cells () && !moved;
             ++c)
          if (population.owned[c])
            {
              moved =
                (lower[c] - built_lower[k]).cwiseAbs ().maxCoeff () >
                  half_skin ||
                (upper[c] - built_upper[k]).cwiseAbs ().maxCoeff () > half_skin;
              ++k;
            }
      }
    moved = max_over_ranks (moved);
    if (moved)
      rebuild (false, extras);
    return moved != 0;
  }


  void
  CellDistribution::gather (const Extras &extras)
  {
    if (is_active && (state == State::distributed || state == State::blocks))
      rebuild (true, extras);
  }


  void
  CellDistribution::refresh_ghosts ()
  {
    if (!is_active || state != State::distributed)
      return;
    Population &p = population;
    // Kept from refresh to refresh, so that a step allocates nothing (MPI
    // stays out of the header; one distribution refreshes at a time).
    static std::vector<MPI_Request> requests;
    requests.clear ();
    for (int q = 0; q < size; ++q)
      if (!receive_cells[q].empty ())
        {
          requests.emplace_back ();
          MPI_Irecv (receive_buffer[q].data (),
                     int (receive_buffer[q].size ()),
                     MPI_DOUBLE,
                     q,
                     refresh_tag,
                     MPI_COMM_WORLD,
                     &requests.back ());
        }
    for (int q = 0; q < size; ++q)
      if (!send_cells[q].empty ())
        {
          std::vector<double> &out = send_buffer[q];
          out.clear ();
          for (const unsigned int c : send_cells[q])
            for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
              {
                out.insert (out.end (),
                            p.positions[i].data (),
                            p.positions[i].data () + 3);
                out.insert (out.end (),
                            p.velocities[i].data (),
                            p.velocities[i].data () + 3);
              }
          refresh_bytes += sizeof (double) * out.size ();
          requests.emplace_back ();
          MPI_Isend (out.data (),
                     int (out.size ()),
                     MPI_DOUBLE,
                     q,
                     refresh_tag,
                     MPI_COMM_WORLD,
                     &requests.back ());
        }
    MPI_Waitall (int (requests.size ()), requests.data (), MPI_STATUSES_IGNORE);
    ++refreshes;
    for (int q = 0; q < size; ++q)
      {
        const double *in = receive_buffer[q].data ();
        for (const unsigned int c : receive_cells[q])
          for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
            {
              p.positions[i]  = Vec3 (in[0], in[1], in[2]);
              p.velocities[i] = Vec3 (in[3], in[4], in[5]);
              in += 6;
            }
      }
  }


} // namespace cello
