#include <cello/base/exceptions.h>
#include <cello/output/appended_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cello
{
  void
  append_before_tail (const std::string &path,
                      const std::string &entry,
                      const std::string &tail)
  {
    const auto fail = [&path] (const int why) {
      throw RunError ("cannot write '" + path + "': " + std::strerror (why));
    };
    const int fd = open (path.c_str (), O_WRONLY);
    if (fd < 0)
      fail (errno);
    struct stat status;
    if (fstat (fd, &status) != 0 ||
        status.st_size < static_cast<off_t> (tail.size ()))
      {
        const int why = errno != 0 ? errno : EINVAL;
        close (fd);
        fail (why);
      }
    const off_t       at   = status.st_size - static_cast<off_t> (tail.size ());
    const std::string text = entry + tail;
    const ssize_t     written = pwrite (fd, text.data (), text.size (), at);
    if (written != static_cast<ssize_t> (text.size ()))
      {
        // A full disk, say: the file as it was (its tail in the place it
        // had, which needs no new space), so that the index stays whole.
        const int why = written < 0 ? errno : ENOSPC;
        if (pwrite (fd, tail.data (), tail.size (), at) ==
            static_cast<ssize_t> (tail.size ()))
          (void)ftruncate (fd, status.st_size);
        close (fd);
        fail (why);
      }
    if (close (fd) != 0)
      fail (errno);
  }
} // namespace cello
