// statistics.csv: one row per output time, columns fixed by the first row.
#ifndef CELLO_OUTPUT_STATISTICS_TABLE_H
#define CELLO_OUTPUT_STATISTICS_TABLE_H

#include <string>
#include <utility>
#include <vector>

namespace cello
{
  class StatisticsTable
  {
  public:
    using Row = std::vector<std::pair<std::string, double>>;

    /// Appends a row; its column names must be those of the first row.
    void
    add_row (const Row &row);

    /// Rewrites the whole file atomically (header line, then the rows).
    void
    write (const std::string &path) const;

    std::size_t
    n_rows () const
    {
      return rows.size ();
    }

  private:
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
  };
} // namespace cello

#endif
