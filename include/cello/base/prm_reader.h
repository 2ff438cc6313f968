// Reading deal.II-style parameter files (.prm) and --set overrides into a
// list of located assignments. This front end knows no declarations: it
// only records who set what where, so that the resolver can name the file
// and line of every mistake.
#ifndef CELLO_BASE_PRM_READER_H
#define CELLO_BASE_PRM_READER_H

#include <cello/base/parameter_values.h>

#include <string>
#include <vector>

namespace cello
{
  /// "set <entry> = <value>" inside the subsections @p sections.
  struct Assignment
  {
    std::vector<std::string> sections;
    /// Line of each "subsection" in @p sections (0 for --set overrides).
    std::vector<unsigned int> section_lines;
    std::string               entry;
    std::string               value;
    ValueOrigin               origin;

    /// "Section/Sub/Entry"
    std::string
    path () const;
  };

  /**
   * Reads @p filename. Understands "subsection NAME", "end",
   * "set NAME = VALUE", "include FILE" (relative to the including file),
   * '#' comments and '\' line continuation. Throws InputError naming the
   * file and line on anything else.
   */
  std::vector<Assignment>
  read_prm_file (const std::string &filename);

  /// Parses "Section/Sub/Entry=value" given on the command line.
  Assignment
  parse_override (const std::string &text);

  /// The value of @p path set last by @p assignments, or @p fallback.
  std::string
  last_value (const std::vector<Assignment> &assignments,
              const std::string             &path,
              const std::string             &fallback,
              ValueOrigin                   *origin = nullptr);
} // namespace cello

#endif
