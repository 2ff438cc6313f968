// A locally applied force (Promayon et al. 2003, §2.2.2): a total force F
// shared equally by the nodes of a node set of every cell, with a time
// profile — a linear ramp from 0 to F over the ramp time, held, and
// removed at the release time. An optional opposite node set receives −F,
// the pair of an optical trap pulling two beads apart.
#include <cello/base/exceptions.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_sets.h>

#include <algorithm>

namespace cello
{
  namespace
  {
    class AppliedLoad : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Node set",
                         "highest 5 along z",
                         Pattern::text (),
                         "",
                         "Nodes of every cell that share the force, chosen "
                         "on the initial shape (see Fixed nodes/Node set for "
                         "the forms).");
        section.declare ("Opposite node set",
                         "",
                         Pattern::text (),
                         "",
                         "If not empty, nodes that share the opposite force "
                         "−F (two traps pulling apart).");
        section.declare ("Force",
                         "0, 0, -10",
                         Pattern::real_list (3, 3),
                         "pN",
                         "Total force F on the node set of each cell.");
        section.declare ("Ramp time",
                         "0",
                         Pattern::real (0),
                         "s",
                         "The force grows linearly from 0 to F over this "
                         "time; 0 applies it at once.");
        section.declare ("Release time",
                         "1e30",
                         Pattern::real (0),
                         "s",
                         "Time at which the force is removed (by default "
                         "never).");
      }

      explicit AppliedLoad (const ParameterValues &section)
        : section (section)
        , total (to_vec (section.get_point ("Force")))
        , ramp_time (section.get_double ("Ramp time"))
        , release_time (section.get_double ("Release time"))
      {
        if (release_time < ramp_time)
          section.fail ("Release time",
                        "comes before the end of the ramp (Ramp time = " +
                          section.get ("Ramp time") + ")");
      }

      void
      initialize (Population &p) override
      {
        nodes    = select (p, "Node set");
        opposite = section.get ("Opposite node set").empty ()
                     ? std::vector<std::vector<unsigned int>> (p.n_cells ())
                     : select (p, "Opposite node set");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          for (const unsigned int i : nodes[c])
            if (std::find (opposite[c].begin (), opposite[c].end (), i) !=
                opposite[c].end ())
              section.fail ("Opposite node set",
                            "shares node " + std::to_string (i) +
                              " with Node set");
      }

      void
      add_forces (Population &p, const StepContext &context) override
      {
        // At the integrator's force time (the midpoint for Euler schemes).
        current = total * factor (context.force_time);
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            const unsigned int first = p.first_node[c];
            for (const unsigned int i : nodes[c])
              p.forces[first + i] += current / double (nodes[c].size ());
            for (const unsigned int i : opposite[c])
              p.forces[first + i] -= current / double (opposite[c].size ());
          }
      }

      void
      report (const Population &p, Tally &t) const override
      {
        t.value ("load_force_x", current[0]);
        t.value ("load_force_y", current[1]);
        t.value ("load_force_z", current[2]);
        Tally::Column &mean_z = t.ratio ("load_set_mean_z");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            {
              Vec3 m = Vec3::Zero ();
              for (const unsigned int i : nodes[c])
                m += p.positions[p.first_node[c] + i];
              mean_z.add (m[2] / double (nodes[c].size ()), 1);
            }
        if (opposite.empty () || opposite[0].empty ())
          return;
        // Two traps: the distance between the two node sets, the cell's
        // extent along the axis joining them (what a microscope measures
        // as its length when the force acts on patches), and its diameter
        // across that axis (twice the largest distance of a node from
        // it), averaged over cells.
        Tally::Column &length   = t.ratio ("pulled_length");
        Tally::Column &extent   = t.ratio ("axial_extent");
        Tally::Column &diameter = t.ratio ("transverse_diameter");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            if (!p.owned[c])
              continue;
            const Vec3 *x = p.positions.data () + p.first_node[c];
            Vec3        a = Vec3::Zero (), b = Vec3::Zero ();
            for (const unsigned int i : nodes[c])
              a += x[i] / double (nodes[c].size ());
            for (const unsigned int i : opposite[c])
              b += x[i] / double (opposite[c].size ());
            const Vec3 axis = (a - b).normalized ();
            double     r = 0, lowest = 0, highest = 0;
            for (unsigned int i = 0; i < p.first_node[c + 1] - p.first_node[c];
                 ++i)
              {
                const Vec3   d     = x[i] - b;
                const double along = d.dot (axis);
                r                  = std::max (r, (d - along * axis).norm ());
                lowest             = std::min (lowest, along);
                highest            = std::max (highest, along);
              }
            length.add ((a - b).norm (), 1);
            diameter.add (2 * r, 1);
            extent.add (highest - lowest, 1);
          }
      }

    private:
      double
      factor (const double t) const
      {
        if (t >= release_time)
          return 0;
        if (ramp_time > 0 && t < ramp_time)
          return t / ramp_time;
        return 1;
      }

      std::vector<std::vector<unsigned int>>
      select (const Population &p, const std::string &entry) const
      {
        std::vector<std::vector<unsigned int>> chosen (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            const std::vector<Vec3> cell (p.positions.begin () +
                                            p.first_node[c],
                                          p.positions.begin () +
                                            p.first_node[c + 1]);
            try
              {
                chosen[c] = select_nodes (cell, section.get (entry));
              }
            catch (const InputError &e)
              {
                section.fail (entry, e.what ());
              }
          }
        return chosen;
      }

      const ParameterValues                  section;
      const Vec3                             total;
      const double                           ramp_time;
      const double                           release_time;
      std::vector<std::vector<unsigned int>> nodes;
      std::vector<std::vector<unsigned int>> opposite;
      Vec3                                   current = Vec3::Zero ();
    };
  } // namespace

  CELLO_REGISTER_EFFECT (AppliedLoad,
                         "load",
                         "Load",
                         "a force shared by a node set of every cell, with a "
                         "ramp, hold and release")
} // namespace cello
