// The cello command line, as a library function so that tests can drive
// it; source/app/cello.cc only forwards main() here.
#ifndef CELLO_APP_COMMAND_LINE_H
#define CELLO_APP_COMMAND_LINE_H

#include <ostream>

namespace cello
{
  /// Exit statuses of the cello command.
  enum ExitStatus : int
  {
    exit_success        = 0,
    exit_bad_input      = 1, ///< bad parameters, overrides, meshes, options
    exit_run_failed     = 2, ///< the run stopped (non-finite state, ...)
    exit_internal_error = 3,
    exit_interrupted    = 4 ///< SIGINT, SIGTERM or SIGHUP: stopped at a step
  };

  int
  run_command_line (int                argc,
                    const char *const *argv,
                    std::ostream      &out,
                    std::ostream      &err);
} // namespace cello

#endif
