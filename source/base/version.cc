#include <cello/base/version.h>

#ifndef CELLO_VERSION
#  define CELLO_VERSION "unknown"
#endif
// CELLO_GIT_REVISION: written at every build
// (scripts/write_git_revision.cmake).
#include "cello_git_revision.h"

namespace cello
{
  std::string
  version_string ()
  {
    return std::string (CELLO_VERSION) + " (git " + CELLO_GIT_REVISION + ")";
  }
} // namespace cello
