#include <cello/base/exceptions.h>
#include <cello/cells/cell_pairs.h>
#include <cello/scenes/cell_distribution.h>

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace cello
{
  namespace
  {
    // What a rebuild knows of every cell: id, centroid in the substrate
    // plane, bounding box.
    constexpr int summary_size = 9;

    struct Summaries
    {
      std::vector<double> data; ///< summary_size per cell

      std::size_t
      size () const
      {
        return data.size () / summary_size;
      }
      unsigned int
      id (const std::size_t k) const
      {
        return unsigned (data[summary_size * k]);
      }
      double
      centre (const std::size_t k, const int axis) const
      {
        return data[summary_size * k + 1 + axis];
      }
      Vec3
      lower (const std::size_t k) const
      {
        return Vec3 (data.data () + summary_size * k + 3);
      }
      Vec3
      upper (const std::size_t k) const
      {
        return Vec3 (data.data () + summary_size * k + 6);
      }
    };

    // Recursive coordinate bisection of cells order[begin, end) into the
    // ranks [first, first + n): split across the longer extent of the
    // centroids, in proportion to the ranks on either side; ties by id, so
    // that the parts are the same whatever order the cells came in.
    void
    bisect (const Summaries          &s,
            std::vector<std::size_t> &order,
            const std::size_t         begin,
            const std::size_t         end,
            const int                 first,
            const int                 n,
            std::vector<int>         &owner)
    {
      if (n == 1 || end - begin <= 1)
        {
          for (std::size_t k = begin; k < end; ++k)
            owner[order[k]] = first;
          return;
        }
      double low[2]  = {std::numeric_limits<double>::max (),
                        std::numeric_limits<double>::max ()};
      double high[2] = {std::numeric_limits<double>::lowest (),
                        std::numeric_limits<double>::lowest ()};
      for (std::size_t k = begin; k < end; ++k)
        for (int a = 0; a < 2; ++a)
          {
            low[a]  = std::min (low[a], s.centre (order[k], a));
            high[a] = std::max (high[a], s.centre (order[k], a));
          }
      const int         axis  = high[0] - low[0] >= high[1] - low[1] ? 0 : 1;
      const int         left  = n / 2;
      const std::size_t split = begin + (end - begin) * left / n;
      std::nth_element (order.begin () + begin,
                        order.begin () + split,
                        order.begin () + end,
                        [&] (const std::size_t x, const std::size_t y) {
                          const double cx = s.centre (x, axis),
                                       cy = s.centre (y, axis);
                          return cx < cy || (cx == cy && s.id (x) < s.id (y));
                        });
      bisect (s, order, begin, split, first, left, owner);
      bisect (s, order, split, end, first + left, n - left, owner);
    }

    // Whether box [lo, hi] comes within @p reach of box [a, b] on every
    // axis (the pair list's test, grown by the reach).
    bool
    near (const Vec3  &lo,
          const Vec3  &hi,
          const Vec3  &a,
          const Vec3  &b,
          const double reach)
    {
      return ((lo.array () - reach <= b.array ()) &&
              (hi.array () + reach >= a.array ()))
        .all ();
    }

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


  // Every cell's record from the rank that sends it (its owner; when the
  // cells are replicated, the rank that will own it) to the ranks that
  // will hold it, and the population, the effects and the extras made
  // again from the records received, in increasing id.
  void
  CellDistribution::rebuild (const bool to_rank_zero, const Extras &extras)
  {
    Population &p          = population;
    const bool  replicated = state == State::replicated;

    // 1. Every rank learns every cell's place (one summary per cell).
    compute_cell_boxes (p, lower, upper);
    Summaries mine, all;
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      if (replicated || p.owned[c])
        {
          const Vec3 centre = p.centroid (c);
          mine.data.insert (mine.data.end (),
                            {double (p.id[c]),
                             centre[0],
                             centre[1],
                             lower[c][0],
                             lower[c][1],
                             lower[c][2],
                             upper[c][0],
                             upper[c][1],
                             upper[c][2]});
        }
    all.data = replicated ? mine.data : gather_over_ranks (mine.data);

    // 2. The new owners, and each rank's region: the box of its cells.
    const std::size_t n_all = all.size ();
    std::vector<int>  owner (n_all, 0);
    if (!to_rank_zero && partition)
      {
        std::vector<Vec3> centres (n_all);
        for (std::size_t k = 0; k < n_all; ++k)
          centres[k] = Vec3 (all.centre (k, 0), all.centre (k, 1), 0);
        owner = partition (centres);
        if (owner.size () != n_all ||
            std::any_of (owner.begin (), owner.end (), [&] (const int q) {
              return q < 0 || q >= size;
            }))
          throw std::logic_error ("the partition the cells follow gave no "
                                  "rank or another number of ranks");
      }
    else if (!to_rank_zero)
      {
        std::vector<std::size_t> order (n_all);
        std::iota (order.begin (), order.end (), 0);
        std::sort (order.begin (),
                   order.end (),
                   [&] (std::size_t x, std::size_t y) {
                     return all.id (x) < all.id (y);
                   });
        bisect (all, order, 0, n_all, 0, size, owner);
      }
    if (!to_rank_zero && n_all > 0)
      {
        std::vector<std::size_t> part (size, 0);
        for (const int q : owner)
          ++part[q];
        largest_parts +=
          double (*std::max_element (part.begin (), part.end ())) * size /
          double (n_all);
      }
    unsigned int n_ids = 0;
    for (std::size_t k = 0; k < n_all; ++k)
      n_ids = std::max (n_ids, all.id (k) + 1);
    std::vector<long> summary_of (n_ids, -1);
    for (std::size_t k = 0; k < n_all; ++k)
      summary_of[all.id (k)] = long (k);
    std::vector<Vec3> region_lower (size, Vec3::Constant (INFINITY)),
      region_upper (size, Vec3::Constant (-INFINITY));
    for (std::size_t k = 0; k < n_all; ++k)
      {
        region_lower[owner[k]] =
          region_lower[owner[k]].cwiseMin (all.lower (k));
        region_upper[owner[k]] =
          region_upper[owner[k]].cwiseMax (all.upper (k));
      }
    const double reach       = range + skin;
    const auto   is_ghost_on = [&] (const std::size_t k, const int q) {
      return !to_rank_zero && owner[k] != q &&
             near (all.lower (k),
                   all.upper (k),
                   region_lower[q],
                   region_upper[q],
                   reach);
    };

    // 3. The records, packed once per cell and sent where they are held.
    for (const auto &effect : effects)
      effect->begin_pack (p);
    const bool has_sample =
      extras.sample && extras.sample->values.size () == p.n_nodes ();
    std::vector<std::vector<char>> out (size);
    std::vector<char>              record;
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      {
        const std::size_t k = std::size_t (summary_of[p.id[c]]);
        if (replicated ? owner[k] != rank : !p.owned[c])
          continue;
        record.clear ();
        ByteWriter         w (record);
        const unsigned int first = p.first_node[c],
                           n     = p.first_node[c + 1] - first;
        w.put (p.id[c]);
        w.put (p.shape[c]);
        w.put (p.type[c]);
        w.put (n);
        w.put (c < p.aggregate.size () ? p.aggregate[c] : -1);
        w.put (extras.apical_node ? (*extras.apical_node)[c] - first : 0u);
        w.put (static_cast<unsigned char> (has_sample));
        w.put (p.positions.data () + first, n);
        w.put (p.velocities.data () + first, n);
        w.put (p.forces.data () + first, n); // the last step's, for output
        w.put (p.masses.data () + first, n);
        w.put (p.mobility.data () + first, n);
        if (has_sample)
          {
            w.put (extras.sample->values.data () + first, n);
            w.put (extras.sample->gradients.data () + first, n);
          }
        for (const auto &effect : effects)
          effect->pack_cell (p, c, w);
        if (state == State::distributed && !to_rank_zero && owner[k] != rank)
          ++migrated;
        for (int q = 0; q < size; ++q)
          {
            const bool owns = owner[k] == q;
            if (!owns && !is_ghost_on (k, q))
              continue;
            ByteWriter to (out[q]);
            to.put (std::uint64_t (record.size ()));
            to.put (static_cast<unsigned char> (owns));
            to.put (record.data (), record.size ());
          }
      }

    // The records hold all that the old population's nodes and the
    // extras' carry: those go now, before the exchange and the new
    // population (the rebuild's peak memory).
    for (auto *nodes :
         {&p.positions, &p.velocities, &p.forces, &p.held_direction})
      std::vector<Vec3> ().swap (*nodes);
    for (auto *values : {&p.masses, &p.mobility})
      std::vector<double> ().swap (*values);
    std::vector<unsigned char> ().swap (p.node_owned);
    if (extras.sample)
      {
        std::vector<double> ().swap (extras.sample->values);
        std::vector<Vec3> ().swap (extras.sample->gradients);
      }

    // 4. The exchange: point to point, each rank's records to itself
    // without a copy.
    std::vector<int> send_counts (size), receive_counts (size);
    for (int q = 0; q < size; ++q)
      {
        if (out[q].size () > std::size_t (std::numeric_limits<int>::max ()))
          throw RunError ("the cells moving to one MPI rank exceed 2 GB in a "
                          "rebuild; run on more ranks");
        send_counts[q] = int (out[q].size ());
      }
    MPI_Alltoall (send_counts.data (),
                  1,
                  MPI_INT,
                  receive_counts.data (),
                  1,
                  MPI_INT,
                  MPI_COMM_WORLD);
    std::vector<std::vector<char>> received (size);
    std::vector<MPI_Request>       exchange;
    constexpr int                  record_tag = 7318;
    for (int q = 0; q < size; ++q)
      if (q != rank && receive_counts[q] > 0)
        {
          received[q].resize (std::size_t (receive_counts[q]));
          exchange.emplace_back ();
          MPI_Irecv (received[q].data (),
                     receive_counts[q],
                     MPI_CHAR,
                     q,
                     record_tag,
                     MPI_COMM_WORLD,
                     &exchange.back ());
        }
    for (int q = 0; q < size; ++q)
      if (q != rank && send_counts[q] > 0)
        {
          exchange.emplace_back ();
          MPI_Isend (out[q].data (),
                     send_counts[q],
                     MPI_CHAR,
                     q,
                     record_tag,
                     MPI_COMM_WORLD,
                     &exchange.back ());
        }
    MPI_Waitall (int (exchange.size ()), exchange.data (), MPI_STATUSES_IGNORE);
    for (int q = 0; q < size; ++q)
      if (q != rank)
        std::vector<char> ().swap (out[q]);
    received[rank].swap (out[rank]);

    // 5. The records received, in increasing id.
    struct Received
    {
      unsigned int id, n_nodes;
      bool         owned;
      const char  *begin, *end;
    };
    std::vector<Received> records;
    std::size_t           total_nodes = 0;
    for (const std::vector<char> &from : received)
      for (const char *at = from.data (), *end = at + from.size (); at < end;)
        {
          ByteReader          head (at, end);
          const std::uint64_t length = head.get<std::uint64_t> ();
          const bool          owns   = head.get<unsigned char> () != 0;
          const char         *begin  = at + sizeof (std::uint64_t) + 1;
          // (id, shape, type, nodes: the record's first four words)
          unsigned int id = 0, n = 0;
          std::memcpy (&id, begin, sizeof id);
          std::memcpy (&n, begin + 3 * sizeof n, sizeof n);
          records.push_back ({id, n, owns, begin, begin + length});
          total_nodes += n;
          at = begin + length;
        }
    std::sort (records.begin (),
               records.end (),
               [] (const Received &x, const Received &y) {
                 return x.id < y.id;
               });

    // 6. The new population.
    Population q;
    q.shapes                  = std::move (p.shapes);
    q.type_names              = std::move (p.type_names);
    q.type_group              = std::move (p.type_group);
    q.group_names             = std::move (p.group_names);
    q.random_seed             = p.random_seed;
    q.largest_cell_size       = p.largest_cell_size;
    q.cells_in_scene          = p.cells_in_scene;
    const bool  has_aggregate = !p.aggregate.empty ();
    FieldSample sample;
    if (extras.sample)
      sample.clump_centre = extras.sample->clump_centre;
    std::vector<unsigned int> apical;
    std::vector<ByteReader>   readers;
    bool                      records_sampled = true;
    for (auto *nodes : {&q.positions,
                        &q.velocities,
                        &q.forces,
                        &q.held_direction,
                        &sample.gradients})
      nodes->reserve (total_nodes);
    for (auto *values : {&q.masses, &q.mobility, &sample.values})
      values->reserve (total_nodes);
    q.node_owned.reserve (total_nodes);
    for (const Received &r : records)
      {
        ByteReader         in (r.begin, r.end);
        const unsigned int first = q.n_nodes ();
        q.id.push_back (in.get<unsigned int> ());
        q.shape.push_back (in.get<unsigned int> ());
        q.type.push_back (in.get<unsigned int> ());
        const unsigned int n = in.get<unsigned int> ();
        q.owned.push_back (r.owned);
        q.aggregate.push_back (in.get<int> ());
        apical.push_back (first + in.get<unsigned int> ());
        const bool sampled = in.get<unsigned char> () != 0;
        records_sampled    = records_sampled && sampled;
        q.first_node.push_back (first + n);
        for (auto *nodes : {&q.positions, &q.velocities, &q.forces})
          {
            nodes->resize (first + n);
            in.get (nodes->data () + first, n);
          }
        for (auto *values : {&q.masses, &q.mobility})
          {
            values->resize (first + n);
            in.get (values->data () + first, n);
          }
        if (sampled)
          {
            sample.values.resize (first + n);
            sample.gradients.resize (first + n);
            in.get (sample.values.data () + first, n);
            in.get (sample.gradients.data () + first, n);
          }
        q.held_direction.resize (first + n, Vec3::Zero ());
        q.node_owned.resize (first + n, r.owned);
        readers.push_back (in);
      }
    if (!has_aggregate)
      q.aggregate.clear ();
    p = std::move (q);
    if (extras.sample)
      {
        if (has_sample && records_sampled)
          {
            extras.sample->values    = std::move (sample.values);
            extras.sample->gradients = std::move (sample.gradients);
          }
        else
          {
            extras.sample->values.clear ();
            extras.sample->gradients.clear ();
          }
      }
    if (extras.apical_node)
      *extras.apical_node = std::move (apical);
    for (const auto &effect : effects)
      effect->begin_cells (p);
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      for (const auto &effect : effects)
        effect->unpack_cell (p, c, readers[c]);
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      if (!readers[c].done ())
        throw RunError ("internal error: the record of cell " +
                        std::to_string (p.id[c]) +
                        " was not read to its end (an effect's pack_cell() "
                        "and unpack_cell() disagree)");
    for (const auto &effect : effects)
      effect->end_cells (p);

    // 7. Who refreshes whom: the same test of the same boxes on both
    // sides, so that the lists match.
    send_cells.assign (size, {});
    receive_cells.assign (size, {});
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      {
        const std::size_t k = std::size_t (summary_of[p.id[c]]);
        if (!p.owned[c])
          receive_cells[owner[k]].push_back (c);
        else
          for (int r = 0; r < size; ++r)
            if (is_ghost_on (k, r))
              send_cells[r].push_back (c);
      }
    send_buffer.assign (size, {});
    receive_buffer.assign (size, {});
    for (int r = 0; r < size; ++r)
      {
        std::size_t nodes = 0;
        for (const unsigned int c : receive_cells[r])
          nodes += p.first_node[c + 1] - p.first_node[c];
        receive_buffer[r].resize (6 * nodes);
      }
    compute_cell_boxes (p, lower, upper);
    built_lower.clear ();
    built_upper.clear ();
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      if (p.owned[c])
        {
          built_lower.push_back (lower[c]);
          built_upper.push_back (upper[c]);
        }
    state = to_rank_zero ? State::gathered : State::distributed;
    ++rebuilds;
    if (!to_rank_zero)
      {
        ++distributing_rebuilds;
        ghosts_after_rebuilds += n_ghosts ();
      }
  }
} // namespace cello
