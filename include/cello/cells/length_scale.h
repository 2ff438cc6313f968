// A length that constraints measure their violations against.
#ifndef CELLO_CELLS_LENGTH_SCALE_H
#define CELLO_CELLS_LENGTH_SCALE_H

#include <cello/cells/population.h>

#include <algorithm>

namespace cello
{
  /// The largest bounding-box diagonal of any cell, µm (1 if there is none):
  /// as the builder measured it over every cell it placed, so that ranks
  /// holding different cells agree, or else of the cells held.
  inline double
  largest_cell_size (const Population &p)
  {
    if (p.largest_cell_size > 0)
      return p.largest_cell_size;
    double size = 0;
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      {
        Vec3 low  = p.positions[p.first_node[c]];
        Vec3 high = low;
        for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
          {
            low  = low.cwiseMin (p.positions[i]);
            high = high.cwiseMax (p.positions[i]);
          }
        size = std::max (size, (high - low).norm ());
      }
    return size > 0 ? size : 1.0;
  }
} // namespace cello

#endif
