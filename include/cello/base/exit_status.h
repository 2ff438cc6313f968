// The exit statuses of the cello command: the command line returns them,
// and a rank that stops all ranks of a distributed run exits with one.
#ifndef CELLO_BASE_EXIT_STATUS_H
#define CELLO_BASE_EXIT_STATUS_H

namespace cello
{
  enum ExitStatus : int
  {
    exit_success        = 0,
    exit_bad_input      = 1, ///< bad parameters, overrides, meshes, options
    exit_run_failed     = 2, ///< the run stopped (non-finite state, ...)
    exit_internal_error = 3,
    exit_interrupted    = 4 ///< SIGINT, SIGTERM or SIGHUP: stopped at a step
  };
} // namespace cello

#endif
