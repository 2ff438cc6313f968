#include <cello/base/wait_policy.h>

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace cello
{
  void
  use_passive_wait_policy (const int threads, char **argv)
  {
    if (threads <= 1 || std::getenv ("OMP_WAIT_POLICY") ||
        std::getenv ("GOMP_SPINCOUNT"))
      return;
    if (setenv ("OMP_WAIT_POLICY", "PASSIVE", 1) != 0)
      return;
    // Only returns on failure; the environment then says PASSIVE although
    // libgomp has its default, which changes nothing else.
    execv ("/proc/self/exe", argv);
  }


  int
  threads_requested (const int argc, char **argv)
  {
    // The value of an option that takes one is not an option (a --set of
    // "--threads" is a value).
    const char *const with_value[] = {"--set",
                                      "--output",
                                      "--max-steps",
                                      "--restart"};
    for (int i = 1; i < argc; ++i)
      {
        if (std::strcmp (argv[i], "--threads") == 0)
          return i + 1 < argc ? std::atoi (argv[i + 1]) : 1;
        if (std::strncmp (argv[i], "--threads=", 10) == 0)
          return std::atoi (argv[i] + 10);
        // (An option given last without its value has none to skip: the
        // command line says so after this.)
        for (const char *option : with_value)
          if (std::strcmp (argv[i], option) == 0)
            {
              ++i;
              break;
            }
      }
    return 1;
  }
} // namespace cello
