// The statistics of a step as reductions over cells (statistics.csv
// columns, summary.json). An effect or the time loop declares its columns
// (sum, maximum, ratio of two sums, norm of a summed vector, a value every
// rank knows, connected components of cells) and adds what each cell it
// owns contributes. Sums are exact (base/exact_sum.h), so neither the order
// of the cells nor how they are spread over MPI ranks changes a column by
// one bit: with cells distributed, every rank tallies its own cells and
// reduce_over_ranks() (scenes/cell_distribution.h) combines the tallies.
//
// Every rank must declare the same columns in the same order, whether or
// not it holds cells: declare first, then loop over the cells.
#ifndef CELLO_OUTPUT_TALLY_H
#define CELLO_OUTPUT_TALLY_H

#include <cello/base/exact_sum.h>
#include <cello/geometry/vec.h>

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace cello
{
  class Tally
  {
  public:
    using Observables = std::vector<std::pair<std::string, double>>;

    enum class Kind
    {
      sum,        ///< Σ x
      maximum,    ///< max x (a default when nothing was added anywhere)
      ratio,      ///< Σ a / Σ b (0 when Σ b = 0): means, fractions
      norm,       ///< |Σ v|
      value,      ///< the same on every rank; not reduced
      components, ///< connected components of cells joined by edges
    };

    class Column
    {
    public:
      /// sum, maximum
      void
      add (double x);
      /// ratio: a term of the numerator and one of the denominator
      void
      add (double numerator, double denominator);
      /// norm
      void
      add (const Vec3 &v);
      /// components: a cell (by id) that counts, and an edge between two
      void
      add_cell ();
      void
      add_edge (unsigned int a, unsigned int b);

    private:
      friend class Tally;
      Column (std::string name, Kind kind);

      std::string               name, second_name;
      Kind                      kind;
      ExactSum                  part[3];
      double                    largest, if_empty = 0, known = 0;
      std::vector<unsigned int> edges; ///< id pairs (components)
      // components, after finish(): (id, smallest id of its component)
      // for every cell in an edge, sorted, and the two columns' values
      std::vector<std::pair<unsigned int, unsigned int>> root;
      double n_components = 0, largest_component = 0;
    };

    Column &
    sum (const std::string &name);
    Column &
    maximum (const std::string &name, double if_empty = 0);
    Column &
    ratio (const std::string &name);
    Column &
    norm (const std::string &name);
    void
    value (const std::string &name, double value);
    /// Two columns: how many components of two or more cells there are
    /// (@p count_name), and the size of the largest (@p largest_name; 1 if
    /// cells were added but no edge, 0 if none).
    Column &
    components (const std::string &count_name, const std::string &largest_name);

    /// The columns in the order they were declared (after finish()).
    Observables
    observables () const;

    /// The smallest cell id in @p id's component of the components column
    /// @p count_name, or −1 if the cell is in no edge (after finish()).
    int
    component_of (const std::string &count_name, unsigned int id) const;

    /// What a reduction over ranks combines: the sums' limbs (added limb
    /// by limb), their non-finite parts (added), the maxima (max), and
    /// the edges and cell counts (concatenated).
    struct Parts
    {
      std::vector<std::int64_t> limbs;
      std::vector<double>       specials, maxima;
      std::vector<double>       edges; ///< cell ids (exact in a double)
    };
    Parts
    parts () const;
    /// Takes back the combined parts (all ranks' edges, rank after rank).
    void
    set_parts (const Parts &combined);

    /// Computes the components (after the reduction, or with one rank).
    void
    finish ();

  private:
    Column &
    declare (const std::string &name, Kind kind);

    std::deque<Column> columns;
    bool               finished = false;
  };
} // namespace cello

#endif
