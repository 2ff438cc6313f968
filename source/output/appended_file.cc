#include <cello/base/exceptions.h>
#include <cello/output/appended_file.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace cello
{
  void
  append_before_tail (const std::string &path,
                      const std::string &entry,
                      const std::string &tail)
  {
    std::fstream file (path, std::ios::in | std::ios::out | std::ios::binary);
    if (file)
      file.seekp (-static_cast<long> (tail.size ()), std::ios::end);
    if (!file || !(file << entry + tail) || !file.flush ())
      throw RunError ("cannot write '" + path + "': " + std::strerror (errno));
  }
} // namespace cello
