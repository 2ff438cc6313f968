#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace cello
{
  void
  check_input_file (const std::string   &filename,
                    const std::string   &kind,
                    const std::uintmax_t max_bytes)
  {
    namespace fs = std::filesystem;
    const std::string head =
      "cannot open " + kind + " file '" + filename + "': ";
    std::error_code error;
    const auto      status = fs::status (filename, error);
    if (error || !fs::exists (status))
      throw InputError (
        head + (error ? error.message () : std::string ("no such file")));
    if (fs::is_directory (status))
      throw InputError (head + "it is a directory");
    if (!fs::is_regular_file (status))
      throw InputError (head + "not a regular file (a device or a pipe)");
    const auto size = fs::file_size (filename, error);
    if (!error && size > max_bytes)
      throw InputError (head + "too large for a " + kind + " file (" +
                        std::to_string (size) + " bytes, at most " +
                        std::to_string (max_bytes) + ")");
    if (!std::ifstream (filename))
      throw InputError (head + std::strerror (errno));
  }
} // namespace cello
