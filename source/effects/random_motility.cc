// Persistent random motion (§4.1): each cell crawls with a force of fixed
// magnitude in a direction it holds for t_random = −p log(1 − r), then
// draws a new direction (an angle uniform in [0, 2π) in the substrate
// plane, or uniform on the sphere) and a new duration. The force is spread
// evenly over the cell's nodes, so it moves the cell without deforming it.
// Every cell draws from its own generator, seeded from Scene/Random seed
// and the cell's id: a run is the same whatever the thread count, the
// order in which cells are visited or the rank that builds the cell.
#include <cello/base/replayed_stream.h>
#include <cello/base/threads.h>
#include <cello/effects/interface.h>
#include <cello/effects/per_type.h>

#include <cmath>
#include <random>

namespace cello
{
  namespace
  {
    class RandomMotility : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Force",
                         "1",
                         Pattern::real_list (1, 64, 0),
                         "pN",
                         "Magnitude of the crawling force on the whole cell, "
                         "per cell type (Cells/Types order) or one for all.");
        section.declare ("Persistence",
                         "60",
                         Pattern::real_list (1, 64, 0),
                         "s",
                         "p: a direction is held for −p log(1 − r), r uniform "
                         "in [0, 1) (mean p), per cell type or one for all.");
        section.declare ("Directions",
                         "planar",
                         Pattern::selection ({"planar", "3D"}),
                         "",
                         "In the substrate plane, or uniform on the sphere.");
      }

      explicit RandomMotility (const ParameterValues &section)
        : section (section)
        , planar (section.get ("Directions") == "planar")
      {
        // A daughter of a division starts her own stream and count, and
        // goes on in her mother's direction for the time it has left.
        cell_state.declare_streams (streams, "numbers drawn", stream_index);
        cell_state.declare (direction, "direction", OnDivision::copy);
        cell_state.declare (remaining, "remaining", OnDivision::copy);
        cell_state.declare (changes, "changes", OnDivision::kept_by_mother);
      }

      void
      initialize (Population &p) override
      {
        force       = per_type_values (section, "Force", p);
        persistence = per_type_values (section, "Persistence", p);
        streams.clear ();
        streams.reserve (p.n_cells ());
        direction.assign (p.n_cells (), Vec3::Zero ());
        remaining.assign (p.n_cells (), 0.0);
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            streams.push_back (stream_of (p, c));
            draw (c, p);
          }
        changes.assign (p.n_cells (), 0);
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        // ~1 ns a node on one thread.
        parallel_for (p.n_cells (), 1.0 * p.n_nodes (), [&] (const long c) {
          const unsigned int n = p.first_node[c + 1] - p.first_node[c];
          const Vec3         f = force[p.type[c]] / double (n) * direction[c];
          for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
            p.forces[i] += f;
        });
      }

      void
      after_step (Population &p, const StepContext &context) override
      {
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            if (force[p.type[c]] == 0)
              continue; // the clump, or a type that does not crawl
            remaining[c] -= context.dt;
            if (remaining[c] <= 0)
              {
                // A stream drawn from within a thousand steps of the last
                // keeps its generator (base/replayed_stream.h).
                draw (c, p, persistence[p.type[c]] < 1000 * context.dt);
                ++changes[c];
              }
          }
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &total = t.sum ("motility_direction_changes");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            total.add (double (changes[c]));
      }

      // A cell's generator, direction, time left and count travel with it
      // (cell_state).
      bool
      distributes () const override
      {
        return true;
      }

    private:
      // Stream 1 of cell c (the placement used the scene's stream), named
      // by its id: the same on whichever rank holds the cell.
      static constexpr std::uint64_t stream_index = 1;
      static ReplayedStream
      stream_of (const Population &p, const unsigned int c)
      {
        return ReplayedStream (p.random_seed, stream_index, p.id[c]);
      }

      void
      draw (const unsigned int c, const Population &p, const bool often = false)
      {
        streams[c].draw (
          [&] (auto &g) {
            std::uniform_real_distribution<double> uniform (0, 1);
            const double angle = 2 * M_PI * uniform (g);
            if (planar)
              direction[c] = Vec3 (std::cos (angle), std::sin (angle), 0);
            else
              {
                const double z = 2 * uniform (g) - 1, s = std::sqrt (1 - z * z);
                direction[c] =
                  Vec3 (s * std::cos (angle), s * std::sin (angle), z);
              }
            // −p log(1 − r), r in [0, 1): never infinite.
            remaining[c] = -persistence[p.type[c]] * std::log1p (-uniform (g));
          },
          often);
      }

      const ParameterValues section;
      const bool            planar;
      std::vector<double>   force, persistence;
      /// Per cell, its random stream (base/replayed_stream.h).
      std::vector<ReplayedStream> streams;
      std::vector<Vec3>           direction;
      std::vector<double>         remaining;
      std::vector<unsigned long>  changes; ///< per cell
    };
  } // namespace

  CELLO_REGISTER_EFFECT (RandomMotility,
                         "random motility",
                         "Random motility",
                         "persistent random crawling: a force held in a "
                         "random direction for a random time")
} // namespace cello
