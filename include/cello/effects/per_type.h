// Per-cell-type values of an effect's entry: a list in the order of
// Cells/Types, or one value for every type. The clump (its cells are
// pinned) gets 0.
#ifndef CELLO_EFFECTS_PER_TYPE_H
#define CELLO_EFFECTS_PER_TYPE_H

#include <cello/base/parameter_values.h>
#include <cello/cells/population.h>

#include <string>
#include <vector>

namespace cello
{
  inline std::vector<double>
  per_type_values (const ParameterValues &section,
                   const std::string     &entry,
                   const Population      &p)
  {
    const auto given = section.get_reals (entry);
    // The clump, when there is one, is the last type.
    const size_t n_types = p.type_names.size () - (p.clump_type () >= 0);
    if (given.size () != 1 && given.size () != n_types)
      section.fail (entry,
                    "lists " + std::to_string (given.size ()) +
                      " values; give one per cell type (Cells/Types has " +
                      std::to_string (n_types) + ") or a single value");
    std::vector<double> values (p.type_names.size (), 0.0);
    for (std::size_t t = 0; t < n_types; ++t)
      values[t] = given.size () == 1 ? given[0] : given[t];
    return values;
  }
} // namespace cello

#endif
