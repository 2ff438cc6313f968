// SIGINT, SIGTERM and SIGHUP ask a running scene to stop at the next step
// boundary, where it finishes the frame, records status "interrupted" and
// exits with its own status; a second signal ends the process at once.
#ifndef CELLO_SCENES_INTERRUPTION_H
#define CELLO_SCENES_INTERRUPTION_H

namespace cello
{
  /// Installs the handlers for its lifetime and restores the earlier ones;
  /// nested, only the outermost does (the command line's spans its runs).
  class InterruptionHandlers
  {
  public:
    InterruptionHandlers ();
    ~InterruptionHandlers ();
    InterruptionHandlers (const InterruptionHandlers &) = delete;
    InterruptionHandlers &
    operator= (const InterruptionHandlers &) = delete;

    /// The signal received since installation (SIGINT, SIGTERM, SIGHUP),
    /// or 0.
    static int
    received ();
  };

  /// The name of a signal number ("SIGINT").
  const char *
  signal_name (int signal);
} // namespace cello

#endif
