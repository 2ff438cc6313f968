// The first check of every file cello reads: it exists, is a regular file
// (not a directory, a FIFO or a device such as /dev/zero, which would make
// a reader wait or read without end) and is not larger than a reader of
// its kind could mean.
#ifndef CELLO_BASE_INPUT_FILE_H
#define CELLO_BASE_INPUT_FILE_H

#include <cstdint>
#include <string>

namespace cello
{
  /**
   * Throws InputError "cannot open KIND file 'NAME': REASON" unless
   * @p filename is a readable regular file of at most @p max_bytes.
   */
  void
  check_input_file (const std::string &filename,
                    const std::string &kind,
                    std::uintmax_t     max_bytes);
} // namespace cello

#endif
