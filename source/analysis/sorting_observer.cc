#include <cello/analysis/sorting_observer.h>
#include <cello/analysis/sorting_statistics.h>
#include <cello/base/counter_random.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <iterator>
#include <sstream>

namespace cello
{
  void
  declare_sorting_parameters (SectionSpec &section)
  {
    section.declare ("Statistics",
                     "false",
                     Pattern::boolean (),
                     "",
                     "Measure sorting at every output time: the segregation "
                     "index of the contact graph of the aggregated cells "
                     "(the fraction of contacts within a group of "
                     "Cells/Type groups) against random relabellings, the "
                     "same-group clusters, and the contacts made or lost "
                     "per cell and minute (statistics.csv, summary.json).");
    section.declare ("Contact gap",
                     "1",
                     Pattern::real (0),
                     "µm",
                     "Two cells touch when a node of one lies within this "
                     "of the other's surface.");
    section.declare ("Permutations",
                     "1000",
                     Pattern::integer (0, 1000000),
                     "",
                     "Random relabellings of the groups among the aggregated "
                     "cells in the permutation test (seeded by Scene/Random "
                     "seed and the output's number).");
  }


  SortingObserver::SortingObserver (const ParameterValues &section)
    : on (section.get_bool ("Statistics"))
    , gap (section.get_double ("Contact gap"))
    , permutations (unsigned (section.get_integer ("Permutations")))
  {
    if (on && !(gap > 0))
      section.fail ("Contact gap", "must be positive");
  }


  void
  SortingObserver::find_contacts (const Population                &p,
                                  std::vector<ContactGraph::Edge> &found)
  {
    std::vector<char> counted (p.n_cells ());
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      counted[c] = p.group_of_cell (c) >= 0;
    graph.find (p, gap, counted, found);
  }


  void
  SortingObserver::measure (const Population   &p,
                            const double        time,
                            const unsigned long output)
  {
    if (!on)
      return;
    const unsigned int n_cells = p.n_cells ();
    std::vector<int>   group (n_cells);
    std::vector<Vec3>  centroids (n_cells);
    for (unsigned int c = 0; c < n_cells; ++c)
      {
        group[c]     = p.group_of_cell (c);
        centroids[c] = p.centroid (c);
      }
    std::vector<ContactGraph::Edge> found;
    find_contacts (p, found);
    measure (group, centroids, std::move (found), p, time, output);
  }


  void
  SortingObserver::measure (const std::vector<int>         &group,
                            const std::vector<Vec3>        &centroids_,
                            std::vector<ContactGraph::Edge> contacts,
                            const Population               &p,
                            const double                    time,
                            const unsigned long             output)
  {
    if (!on)
      return;
    const std::vector<std::string> &group_names =
      p.group_names.empty () ? p.type_names : p.group_names;
    const std::uint64_t random_seed = p.random_seed;
    const unsigned int  n_cells     = unsigned (group.size ());
    const unsigned int  n_groups    = unsigned (group_names.size ());
    edges                           = std::move (contacts);
    const SortingStatistics s =
      sorting_statistics (group,
                          n_groups,
                          edges,
                          permutations,
                          mix64 (random_seed ^ mix64 (output + 3)));

    observables.clear ();
    observables.emplace_back ("sorting_aggregated_cells", s.aggregated_cells);
    observables.emplace_back ("sorting_contacts", s.contacts);
    observables.emplace_back ("segregation_index", s.index);
    observables.emplace_back ("heterotypic_contact_fraction",
                              s.contacts > 0 ? 1 - s.index : 0.0);
    observables.emplace_back ("segregation_random_mean", s.random_mean);
    observables.emplace_back ("segregation_random_sd", s.random_sd);
    observables.emplace_back ("segregation_z", s.z);
    observables.emplace_back ("segregation_p", s.p);
    observables.emplace_back ("same_type_clusters", s.clusters);
    for (unsigned int g = 0; g < n_groups; ++g)
      observables.emplace_back ("largest_cluster_fraction_" + group_names[g],
                                s.largest_cluster_fraction[g]);

    // Rearrangement since the previous output, over the cells aggregated
    // then: contacts made or lost (each counts for both of its cells) per
    // cell and minute, and the RMS speed of a cell relative to the mean
    // motion of the neighbours it had then, in µm/min (drift of the whole
    // aggregate does not count).
    std::vector<Vec3> centroids (centroids_);
    double            changes_per_cell_minute = 0, relative_speed = 0;
    if (have_previous && time > previous_time)
      {
        std::vector<ContactGraph::Edge> changed;
        std::set_symmetric_difference (previous_edges.begin (),
                                       previous_edges.end (),
                                       edges.begin (),
                                       edges.end (),
                                       std::back_inserter (changed));
        std::vector<Vec3>         neighbour_motion (n_cells, Vec3::Zero ());
        std::vector<unsigned int> degree (n_cells, 0);
        for (const auto &[a, b] : previous_edges)
          {
            const Vec3 da = centroids[a] - previous_centroids[a];
            const Vec3 db = centroids[b] - previous_centroids[b];
            neighbour_motion[a] += db;
            neighbour_motion[b] += da;
            ++degree[a];
            ++degree[b];
          }
        unsigned int aggregated = 0;
        double       sum2       = 0;
        for (unsigned int c = 0; c < n_cells; ++c)
          if (degree[c] > 0)
            {
              ++aggregated;
              Vec3 relative = centroids[c] - previous_centroids[c] -
                              neighbour_motion[c] / degree[c];
              relative[2] = 0;
              sum2 += relative.squaredNorm ();
            }
        const double minutes = (time - previous_time) / 60;
        if (aggregated > 0)
          {
            changes_per_cell_minute =
              2.0 * double (changed.size ()) / aggregated / minutes;
            relative_speed = std::sqrt (sum2 / aggregated) / minutes;
          }
      }
    observables.emplace_back ("contact_changes_per_cell_minute",
                              changes_per_cell_minute);
    observables.emplace_back ("rearrangement_speed", relative_speed);
    previous_edges.swap (edges);
    edges = previous_edges;
    previous_centroids.swap (centroids);
    previous_time = time;
    have_previous = true;
  }


  void
  SortingObserver::save_state (const std::string &prefix, StateArchive &a) const
  {
    std::vector<std::uint64_t> pairs;
    for (const auto &[x, y] : previous_edges)
      pairs.insert (pairs.end (), {x, y});
    a.put (prefix + "previous contacts", std::move (pairs));
    a.put (prefix + "previous centroids", previous_centroids);
    a.put (prefix + "previous time", std::vector<double>{previous_time});
    a.put_count (prefix + "have previous", have_previous);
    std::vector<double> values;
    std::string         names;
    for (const auto &[name, value] : observables)
      {
        names += name + '\n';
        values.push_back (value);
      }
    a.put (prefix + "last observables/names", names);
    a.put (prefix + "last observables/values", std::move (values));
  }


  void
  SortingObserver::load_state (const std::string &prefix, const StateArchive &a)
  {
    const auto &pairs = a.get_integers (prefix + "previous contacts");
    previous_edges.clear ();
    for (std::size_t k = 0; k + 1 < pairs.size (); k += 2)
      previous_edges.emplace_back (unsigned (pairs[k]),
                                   unsigned (pairs[k + 1]));
    edges            = previous_edges;
    const auto &flat = a.get_reals (prefix + "previous centroids");
    previous_centroids =
      a.get_vectors (prefix + "previous centroids", flat.size () / 3);
    previous_time = a.get_scalar (prefix + "previous time");
    have_previous = a.get_count (prefix + "have previous") != 0;
    std::istringstream names (a.get_text (prefix + "last observables/names"));
    const auto &values = a.get_reals (prefix + "last observables/values");
    observables.clear ();
    std::string name;
    for (std::size_t k = 0; k < values.size () && std::getline (names, name);
         ++k)
      observables.emplace_back (name, values[k]);
  }
} // namespace cello
