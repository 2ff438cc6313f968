// The sorting of a population, measured at every output time (section
// Sorting, on when Sorting/Statistics is true): the contact graph of the
// aggregated cells (cells/contact_graph.h), its segregation statistics with
// a seeded permutation test (analysis/sorting_statistics.h), and how fast
// the aggregate rearranges since the previous output: contacts made or lost
// per cell and minute, and the speed of each cell relative to its former
// neighbours. These are what say whether an aggregate is frozen (a frozen
// aggregate cannot sort, whatever its adhesion table says).
#ifndef CELLO_ANALYSIS_SORTING_OBSERVER_H
#define CELLO_ANALYSIS_SORTING_OBSERVER_H

#include <cello/base/parameter_schema.h>
#include <cello/base/parameter_values.h>
#include <cello/base/state_archive.h>
#include <cello/cells/contact_graph.h>
#include <cello/cells/population.h>

#include <string>
#include <utility>
#include <vector>

namespace cello
{
  void
  declare_sorting_parameters (SectionSpec &section);

  class SortingObserver
  {
  public:
    using Observables = std::vector<std::pair<std::string, double>>;

    explicit SortingObserver (const ParameterValues &section);

    bool
    enabled () const
    {
      return on;
    }

    /**
     * Measures the population at @p time (the @p output -th output); the
     * permutations are seeded by (Scene/Random seed, @p output), so a
     * measurement does not depend on how many were made before.
     */
    void
    measure (const Population &p, double time, unsigned long output);

    /// The contacts among the cells of @p p that sorting counts (cells in
    /// a group), as pairs of local indices (first < second, sorted): what
    /// measure() finds, for a rank to find its part of the graph.
    void
    find_contacts (const Population &p, std::vector<ContactGraph::Edge> &edges);

    /**
     * measure() from a graph found elsewhere (cells distributed over MPI
     * ranks): per cell, by id, its sorting group (−1: not counted) and its
     * centroid; the contacts between ids (first < second, sorted). The
     * groups' names and the seed are @p p's (any part of the population).
     */
    void
    measure (const std::vector<int>         &group,
             const std::vector<Vec3>        &centroids,
             std::vector<ContactGraph::Edge> contacts,
             const Population               &p,
             double                          time,
             unsigned long                   output);

    /// The observables of the last measure(), empty before the first.
    const Observables &
    last () const
    {
      return observables;
    }

    /// The contacts of the last measure() (pairs of cells, sorted).
    const std::vector<ContactGraph::Edge> &
    contacts () const
    {
      return edges;
    }

    /// What the next measurement compares with (the previous output's
    /// contacts, centroids and time, and its observables), for checkpoints.
    void
    save_state (const std::string &prefix, StateArchive &archive) const;
    void
    load_state (const std::string &prefix, const StateArchive &archive);

  private:
    bool         on;
    double       gap;
    unsigned int permutations;

    ContactGraph                    graph;
    std::vector<ContactGraph::Edge> edges, previous_edges;
    std::vector<Vec3>               previous_centroids;
    double                          previous_time = 0;
    bool                            have_previous = false;
    Observables                     observables;
  };
} // namespace cello

#endif
