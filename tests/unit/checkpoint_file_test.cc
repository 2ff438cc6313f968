// The checkpoint's checksum (output/checkpoint_file.h) must cover every
// entry: a change in any entry's bytes, wherever it sorts beside empty
// entries, changes it, and a file whose contents changed is refused.
#include <cello/base/exceptions.h>
#include <cello/output/checkpoint_file.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace cello;

namespace
{
  // Entries of every kind, with empty ones between and around them.
  StateArchive
  archive ()
  {
    StateArchive a;
    a.put ("a/empty reals", std::vector<double> ());
    a.put ("b/reals", std::vector<double>{1.5, -2.25, 3});
    a.put ("c/empty reals", std::vector<double> ());
    a.put ("a/integers", std::vector<std::uint64_t>{7, 8});
    a.put ("b/empty integers", std::vector<std::uint64_t> ());
    a.put ("a/text", std::string ("seven"));
    a.put ("b/empty text", std::string ());
    return a;
  }
} // namespace

TEST (CheckpointFile, ChecksumCoversEveryEntryBesideEmptyOnes)
{
  const std::uint64_t whole = archive_checksum (archive ());
  StateArchive        a     = archive ();
  a.reals["b/reals"][1]     = -2.5;
  EXPECT_NE (archive_checksum (a), whole) << "a real before empty entries";
  a                           = archive ();
  a.integers["a/integers"][0] = 6;
  EXPECT_NE (archive_checksum (a), whole) << "an integer before an empty one";
  a                 = archive ();
  a.texts["a/text"] = "seveN";
  EXPECT_NE (archive_checksum (a), whole) << "a text before an empty one";
  a = archive ();
  a.put ("d/new", std::vector<double> ());
  a.reals["b/reals"][0] = 1.25;
  EXPECT_NE (archive_checksum (a), whole) << "with one more empty entry";
}

TEST (CheckpointFile, WrittenAndReadBackWithItsChecksum)
{
  const std::string path =
    (std::filesystem::temp_directory_path () / "cello_checkpoint_test.h5")
      .string ();
  CheckpointHeader header;
  header.version  = "test";
  header.scene    = "test";
  header.checksum = archive_checksum (archive ());
  write_checkpoint_file (path, archive (), header);
  CheckpointHeader   read;
  const StateArchive back = read_checkpoint_file (path, read);
  EXPECT_EQ (read.format, CheckpointHeader ().format);
  EXPECT_EQ (back.get_reals ("b/reals"), archive ().get_reals ("b/reals"));
  EXPECT_EQ (back.get_integers ("a/integers"),
             archive ().get_integers ("a/integers"));
  EXPECT_EQ (back.get_text ("a/text"), "seven");
  EXPECT_EQ (archive_checksum (back), header.checksum);
  std::filesystem::remove (path);
}
