// The bridge to deal.II's ParameterHandler: declared entries (a
// SectionSpec) and located assignments in, validated values out; and the
// parameter listings in prm, JSON and Markdown. The header is deal.II-free.
#ifndef CELLO_BASE_PARAMETER_HANDLER_H
#define CELLO_BASE_PARAMETER_HANDLER_H

#include <cello/base/parameter_schema.h>
#include <cello/base/parameter_values.h>
#include <cello/base/prm_reader.h>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace cello
{
  /**
   * Says why a section that is not declared may be skipped (for instance
   * "effect 'gravity' is not in Scene/Effects"), or "" if it may not.
   * The argument is the section path, '/'-separated.
   */
  using IgnoredSection = std::function<std::string (const std::string &)>;

  /**
   * Checks every assignment against @p schema — the section and the entry
   * exist, the value matches the entry's Pattern — and returns all values
   * of the schema, defaults filled in, as stored by a
   * dealii::ParameterHandler. Throws InputError naming the file, line,
   * entry and what is allowed. Skipped sections are reported in @p notes.
   */
  ParameterValues
  resolve_parameters (const SectionSpec             &schema,
                      const std::vector<Assignment> &assignments,
                      const IgnoredSection          &ignored,
                      std::vector<std::string>      &notes);

  enum class ParameterFormat
  {
    prm,
    json,
    markdown
  };

  /// "prm", "json" or "md"; throws InputError otherwise.
  ParameterFormat
  parse_parameter_format (const std::string &name);

  /**
   * Writes every entry of @p schema with its value (from @p values when
   * given, otherwise its default), allowed values, unit and documentation.
   */
  void
  print_parameters (const SectionSpec     &schema,
                    const ParameterValues *values,
                    ParameterFormat        format,
                    std::ostream          &out);

  /// The Markdown reference page (doc/parameters.md).
  void
  write_parameter_markdown (const SectionSpec &schema, std::ostream &out);
} // namespace cello

#endif
