#include <cello/base/exceptions.h>

namespace cello
{
  std::string
  location_prefix (const std::string &file, const unsigned int line)
  {
    if (file.empty ())
      return "";
    if (line == 0)
      return file + ": ";
    return file + ":" + std::to_string (line) + ": ";
  }
} // namespace cello
