// The cello command line, as a library function so that tests can drive
// it; source/app/cello.cc only forwards main() here.
#ifndef CELLO_APP_COMMAND_LINE_H
#define CELLO_APP_COMMAND_LINE_H

#include <cello/base/exit_status.h>

#include <ostream>

namespace cello
{
  int
  run_command_line (int                argc,
                    const char *const *argv,
                    std::ostream      &out,
                    std::ostream      &err);
} // namespace cello

#endif
