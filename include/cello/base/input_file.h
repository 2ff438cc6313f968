// The first check of every file cello reads: it exists, is a regular file
// (not a directory, a FIFO or a device such as /dev/zero, which would make
// a reader wait or read without end) and is not larger than a reader of
// its kind could mean.
#ifndef CELLO_BASE_INPUT_FILE_H
#define CELLO_BASE_INPUT_FILE_H

#include <cstdint>
#include <string>
#include <vector>

namespace cello
{
  /**
   * Throws InputError "cannot open KIND file 'NAME': REASON" unless
   * @p filename is a readable regular file of at most @p max_bytes.
   */
  void
  check_input_file (const std::string &filename,
                    const std::string &kind,
                    std::uintmax_t     max_bytes);

  /// A file cello read: what kind (the check's), where, and its content.
  struct InputFileRead
  {
    std::string   kind;
    std::string   path;
    std::uint64_t hash  = 0; ///< content_hash()
    std::uint64_t bytes = 0;
  };

  /// The 64-bit FNV-1a hash of a file's bytes: which content a run read
  /// (a restart refuses another), not a guard against tampering.
  std::uint64_t
  content_hash (const std::string &filename);

  /**
   * While one lives, every file check_input_file() accepts is recorded,
   * once per path, with its content hash: what a scene read (Scene::load
   * keeps the list). One at a time; not thread-safe (a load is serial).
   */
  class InputFileRecord
  {
  public:
    InputFileRecord ();
    ~InputFileRecord ();
    InputFileRecord (const InputFileRecord &) = delete;
    InputFileRecord &
    operator= (const InputFileRecord &) = delete;

    const std::vector<InputFileRead> &
    files () const
    {
      return read;
    }

  private:
    friend void
    check_input_file (const std::string &, const std::string &, std::uintmax_t);
    std::vector<InputFileRead> read;
  };

  /// The files as lines "kind<TAB>hash<TAB>bytes<TAB>path", and back.
  std::string
  describe_input_files (const std::vector<InputFileRead> &files);
  std::vector<InputFileRead>
  parse_input_files (const std::string &text);
} // namespace cello

#endif
