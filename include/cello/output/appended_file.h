// The output files that grow by a line or an entry per frame instead of
// being rewritten (statistics.csv, cells.pvd, field.pvd, cells.xdmf), so
// that an output costs the same after 10 frames or 10,000; and the rule
// by which a restart keeps their part up to its checkpoint.
#ifndef CELLO_OUTPUT_APPENDED_FILE_H
#define CELLO_OUTPUT_APPENDED_FILE_H

#include <string>

namespace cello
{
  /**
   * Writes @p entry over the closing @p tail that ends @p path, then the
   * tail again, in one write, and flushes: an XML index (.pvd, .xdmf)
   * stays valid as it grows. RunError naming the file if it cannot.
   */
  void
  append_before_tail (const std::string &path,
                      const std::string &entry,
                      const std::string &tail);

  /// Whether a row or entry at @p time, as written (12 or 17 digits),
  /// belongs to the run up to a checkpoint at @p checkpoint_time.
  inline bool
  written_by_the_checkpoint (const double time, const double checkpoint_time)
  {
    return time <= checkpoint_time * (1 + 1e-12) + 1e-300;
  }
} // namespace cello

#endif
