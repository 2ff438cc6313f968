// The version of cello, and of the toolchain it was built with.
#ifndef CELLO_BASE_VERSION_H
#define CELLO_BASE_VERSION_H

#include <string>

namespace cello
{
  /// "0.1.0 (git abc1234)"
  std::string
  version_string ();
} // namespace cello

#endif
