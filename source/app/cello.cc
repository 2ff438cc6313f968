// The cello command: a thin main over libcello.
#include <cello/app/command_line.h>

#include <iostream>

int
main (int argc, char **argv)
{
  return cello::run_command_line (argc, argv, std::cout, std::cerr);
}
