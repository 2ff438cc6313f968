#include <cello/output/atomic_file.h>
#include <cello/output/statistics_table.h>

#include <stdexcept>

namespace cello
{
  void
  StatisticsTable::add_row (const Row &row)
  {
    if (columns.empty ())
      for (const auto &item : row)
        columns.push_back (item.first);
    if (row.size () != columns.size ())
      throw std::logic_error ("statistics row with a different set of columns");
    std::vector<double> values;
    for (std::size_t i = 0; i < row.size (); ++i)
      {
        if (row[i].first != columns[i])
          throw std::logic_error ("statistics column '" + row[i].first +
                                  "' where '" + columns[i] + "' was expected");
        values.push_back (row[i].second);
      }
    rows.push_back (std::move (values));
  }


  void
  StatisticsTable::write (const std::string &path) const
  {
    AtomicFile    file (path);
    std::ostream &out = file.stream ();
    out.precision (12);
    for (std::size_t i = 0; i < columns.size (); ++i)
      out << (i ? "," : "") << columns[i];
    out << '\n';
    for (const auto &row : rows)
      {
        for (std::size_t i = 0; i < row.size (); ++i)
          out << (i ? "," : "") << row[i];
        out << '\n';
      }
    file.commit ();
  }
} // namespace cello
