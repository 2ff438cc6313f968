// VTK XML output of the cell surfaces for ParaView: one PolyData file per
// output time and a .pvd collection listing them with their times.
#ifndef CELLO_OUTPUT_VTK_OUTPUT_H
#define CELLO_OUTPUT_VTK_OUTPUT_H

#include <cello/cells/population.h>

#include <string>
#include <utility>
#include <vector>

namespace cello
{
  /**
   * Writes all cell surfaces as one .vtp: node data velocity and force,
   * facet data cell_id, type, aggregate (−1 for a cell in none) and volume
   * (of the facet's cell).
   */
  void
  write_cells_vtp (const Population &population, const std::string &path);

  /// A ParaView time series: (time, file relative to the .pvd) pairs.
  class PvdSeries
  {
  public:
    void
    add (double time, const std::string &relative_file);
    /// Rewrites the whole .pvd atomically.
    void
    write (const std::string &path) const;
    const std::vector<std::pair<double, std::string>> &
    entries () const
    {
      return items;
    }

  private:
    std::vector<std::pair<double, std::string>> items;
  };
} // namespace cello

#endif
