#include <cello/scenes/interruption.h>

#include <csignal>

namespace cello
{
  namespace
  {
    volatile std::sig_atomic_t received_signal = 0;
    using Handler                              = void (*) (int);
    Handler previous_int = SIG_DFL, previous_term = SIG_DFL,
            previous_hup = SIG_DFL;
    // Installed by the command line for the whole command and by every
    // run: the outermost installs and restores, and a signal that came
    // before a run (while its scene loaded) is not forgotten when it
    // starts.
    int depth = 0;

    extern "C" void
    ask_to_stop (const int signal)
    {
      // A second signal: the user means it; the default action ends the
      // process now.
      if (received_signal != 0)
        {
          std::signal (signal, SIG_DFL);
          std::raise (signal);
          return;
        }
      received_signal = signal;
    }
  } // namespace


  InterruptionHandlers::InterruptionHandlers ()
  {
    // Nested (a run inside the command's span): installed again, since a
    // library started in between (PETSc, with MPI) may have put its own
    // in place; the earlier ones and a signal already received stay.
    if (depth++ > 0)
      {
        std::signal (SIGINT, ask_to_stop);
        std::signal (SIGTERM, ask_to_stop);
        std::signal (SIGHUP, ask_to_stop);
        return;
      }
    received_signal = 0;
    previous_int    = std::signal (SIGINT, ask_to_stop);
    previous_term   = std::signal (SIGTERM, ask_to_stop);
    // A closed terminal (or a job scheduler's hang-up) stops the run like
    // SIGTERM, with its summary and checkpoint. SIGQUIT keeps its default
    // (end now, with a core dump): it is how a user asks for exactly that.
    previous_hup = std::signal (SIGHUP, ask_to_stop);
  }


  InterruptionHandlers::~InterruptionHandlers ()
  {
    if (--depth > 0)
      return;
    std::signal (SIGINT, previous_int == SIG_ERR ? SIG_DFL : previous_int);
    std::signal (SIGTERM, previous_term == SIG_ERR ? SIG_DFL : previous_term);
    std::signal (SIGHUP, previous_hup == SIG_ERR ? SIG_DFL : previous_hup);
  }


  int
  InterruptionHandlers::received ()
  {
    return received_signal;
  }


  const char *
  signal_name (const int signal)
  {
    switch (signal)
      {
        case SIGINT:
          return "SIGINT";
        case SIGTERM:
          return "SIGTERM";
        case SIGHUP:
          return "SIGHUP";
        default:
          return "a signal";
      }
  }
} // namespace cello
