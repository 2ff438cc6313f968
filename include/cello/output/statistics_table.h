// statistics.csv: one row per output time, columns fixed by the first row.
// Each row is appended to the file and flushed as it comes, so that the
// cost of an output does not grow with the number written and a killed
// run leaves every row before the last whole.
#ifndef CELLO_OUTPUT_STATISTICS_TABLE_H
#define CELLO_OUTPUT_STATISTICS_TABLE_H

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace cello
{
  class StatisticsTable
  {
  public:
    using Row = std::vector<std::pair<std::string, double>>;

    /// Writes to @p path from the next row on: a new file (header with the
    /// first row) unless @p keep_rows_until_time is given, in which case
    /// the rows of an existing file up to and including that time are kept
    /// (a restart) and the rest cut off. Only the output rank calls it.
    void
    open (const std::string &path, double keep_rows_until_time = -1);

    /// Checks the row's columns against the first row's and, when the
    /// table is open, appends it to the file and flushes.
    void
    add_row (const Row &row);

    std::size_t
    n_rows () const
    {
      return rows;
    }

  private:
    std::string              path;
    std::ofstream            file;
    bool                     header_written = false;
    std::vector<std::string> columns;
    std::size_t              rows = 0;
  };
} // namespace cello

#endif
