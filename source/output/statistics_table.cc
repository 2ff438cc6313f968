#include <cello/base/exceptions.h>
#include <cello/output/appended_file.h>
#include <cello/output/statistics_table.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace cello
{
  namespace
  {
    [[noreturn]] void
    cannot_write (const std::string &path)
    {
      throw RunError ("cannot write '" + path + "': " + std::strerror (errno));
    }
  } // namespace


  void
  StatisticsTable::open (const std::string &path_,
                         const double       keep_rows_until_time)
  {
    path = path_;
    if (keep_rows_until_time < 0)
      {
        file.open (path, std::ios::binary | std::ios::trunc);
        if (!file)
          cannot_write (path);
        return;
      }
    // A restart: the header and the rows up to the checkpoint's time stay,
    // the rows a killed run wrote after it go.
    std::ifstream in (path, std::ios::binary);
    if (!in)
      throw RunError ("cannot read '" + path +
                      "' to continue it: " + std::strerror (errno));
    std::string header, line;
    std::getline (in, header);
    std::ostringstream kept;
    kept << header << '\n';
    std::istringstream names (header);
    for (std::string name; std::getline (names, name, ',');)
      columns.push_back (name);
    while (std::getline (in, line))
      {
        if (line.empty ())
          continue;
        const double time = std::strtod (line.c_str (), nullptr);
        if (!written_by_the_checkpoint (time, keep_rows_until_time))
          break;
        kept << line << '\n';
        ++rows;
      }
    in.close ();
    file.open (path, std::ios::binary | std::ios::trunc);
    if (!file || !(file << kept.str ()) || !file.flush ())
      cannot_write (path);
    header_written = true;
  }


  void
  StatisticsTable::add_row (const Row &row)
  {
    if (columns.empty ())
      for (const auto &item : row)
        columns.push_back (item.first);
    if (row.size () != columns.size ())
      throw std::logic_error ("statistics row with a different set of columns");
    for (std::size_t i = 0; i < row.size (); ++i)
      if (row[i].first != columns[i])
        throw std::logic_error ("statistics column '" + row[i].first +
                                "' where '" + columns[i] + "' was expected");
    ++rows;
    if (!file.is_open ())
      return;
    std::ostringstream out;
    out.precision (12);
    if (!header_written)
      {
        for (std::size_t i = 0; i < columns.size (); ++i)
          out << (i ? "," : "") << columns[i];
        out << '\n';
        header_written = true;
      }
    for (std::size_t i = 0; i < row.size (); ++i)
      out << (i ? "," : "") << row[i].second;
    out << '\n';
    // One write of the whole row, then a flush: a reader (or a killed
    // run) sees whole rows. A row that does not fit (a full disk) is cut
    // off again.
    const auto before = file.tellp ();
    if (!(file << out.str ()) || !file.flush ())
      {
        const int why = errno;
        file.close ();
        std::error_code error;
        if (before >= 0)
          std::filesystem::resize_file (path,
                                        static_cast<std::uintmax_t> (before),
                                        error);
        errno = why;
        cannot_write (path);
      }
  }
} // namespace cello
