#include <cello/base/exceptions.h>
#include <cello/output/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace cello
{
  AtomicFile::AtomicFile (std::string path_)
    : path (std::move (path_))
    , temporary (path + ".cello-tmp")
    , out (temporary, std::ios::binary | std::ios::trunc)
  {
    if (!out)
      throw RunError ("cannot write '" + temporary +
                      "': " + std::strerror (errno));
    out.precision (17);
  }


  AtomicFile::~AtomicFile ()
  {
    if (!committed)
      {
        out.close ();
        std::remove (temporary.c_str ());
      }
  }


  void
  AtomicFile::commit ()
  {
    out.flush ();
    const bool good = static_cast<bool> (out);
    out.close ();
    if (!good || std::rename (temporary.c_str (), path.c_str ()) != 0)
      throw RunError ("cannot write '" + path + "': " + std::strerror (errno));
    committed = true;
  }


  void
  write_file_atomically (const std::string &path, const std::string &text)
  {
    AtomicFile file (path);
    file.stream () << text;
    file.commit ();
  }
} // namespace cello
