// A file written under a temporary name and renamed into place on
// commit(), so that a crash or an error never leaves a half-written file.
#ifndef CELLO_OUTPUT_ATOMIC_FILE_H
#define CELLO_OUTPUT_ATOMIC_FILE_H

#include <fstream>
#include <string>

namespace cello
{
  class AtomicFile
  {
  public:
    /// Opens "<path>.cello-tmp" (a name no user file has: a later run may
    /// remove it) for writing; throws RunError if it cannot.
    explicit AtomicFile (std::string path);
    /// Removes the temporary file if commit() was not reached.
    ~AtomicFile ();
    AtomicFile (const AtomicFile &) = delete;
    AtomicFile &
    operator= (const AtomicFile &) = delete;

    std::ostream &
    stream ()
    {
      return out;
    }

    /// Flushes, closes and renames the file into place.
    void
    commit ();

  private:
    std::string   path;
    std::string   temporary;
    std::ofstream out;
    bool          committed = false;
  };

  /// Writes @p text to @p path atomically.
  void
  write_file_atomically (const std::string &path, const std::string &text);
} // namespace cello

#endif
