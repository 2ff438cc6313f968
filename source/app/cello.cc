// The cello command: a thin main over libcello.
#include <cello/app/command_line.h>
#include <cello/base/wait_policy.h>

#include <iostream>

int
main (int argc, char **argv)
{
  // Before anything else: may start the program again (base/wait_policy.h).
  cello::use_passive_wait_policy (cello::threads_requested (argc, argv), argv);
  return cello::run_command_line (argc, argv, std::cout, std::cerr);
}
