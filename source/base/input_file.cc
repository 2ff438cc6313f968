#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cello
{
  namespace
  {
    InputFileRecord *active_record = nullptr;
  }


  InputFileRecord::InputFileRecord ()
  {
    active_record = this;
  }


  InputFileRecord::~InputFileRecord ()
  {
    if (active_record == this)
      active_record = nullptr;
  }


  std::uint64_t
  content_hash (const std::string &filename)
  {
    std::ifstream in (filename, std::ios::binary);
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    char          buffer[1 << 16];
    while (in)
      {
        in.read (buffer, sizeof (buffer));
        for (std::streamsize k = 0; k < in.gcount (); ++k)
          {
            hash ^= static_cast<unsigned char> (buffer[k]);
            hash *= 0x100000001b3ULL;
          }
      }
    return hash;
  }


  std::string
  describe_input_files (const std::vector<InputFileRead> &files)
  {
    std::ostringstream text;
    for (const auto &f : files)
      text << f.kind << '\t' << std::hex << f.hash << std::dec << '\t'
           << f.bytes << '\t' << f.path << '\n';
    return text.str ();
  }


  std::vector<InputFileRead>
  parse_input_files (const std::string &text)
  {
    std::vector<InputFileRead> files;
    std::istringstream         lines (text);
    for (std::string line; std::getline (lines, line);)
      {
        std::istringstream fields (line);
        InputFileRead      f;
        std::string        hash, bytes;
        if (std::getline (fields, f.kind, '\t') &&
            std::getline (fields, hash, '\t') &&
            std::getline (fields, bytes, '\t') && std::getline (fields, f.path))
          {
            f.hash  = std::stoull (hash, nullptr, 16);
            f.bytes = std::stoull (bytes);
            files.push_back (f);
          }
      }
    return files;
  }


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
    if (active_record == nullptr)
      return;
    const std::string path =
      fs::absolute (filename, error).lexically_normal ().string ();
    for (const auto &f : active_record->read)
      if (f.path == path)
        return;
    active_record->read.push_back (
      {kind, path, content_hash (filename), std::uint64_t (size)});
  }
} // namespace cello
