#include <cello/base/version.h>

#ifndef CELLO_VERSION
#  define CELLO_VERSION "unknown"
#endif
#ifndef CELLO_GIT_REVISION
#  define CELLO_GIT_REVISION "unknown"
#endif

namespace cello
{
  std::string
  version_string ()
  {
    return std::string (CELLO_VERSION) + " (git " + CELLO_GIT_REVISION + ")";
  }
} // namespace cello
