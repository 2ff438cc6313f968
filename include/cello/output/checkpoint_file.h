// A checkpoint as one HDF5 file (Debian's libhdf5, the OpenMPI build that
// deal.II links; written by one process): every entry of a StateArchive
// is a dataset at its path — reals as float64, integers as uint64, texts
// as variable-length UTF-8 strings — and the root carries the attributes
// "format", "cello version", "scene" and "checksum" (CRC-32 over the
// entries in order). Written under PATH.cello-tmp and renamed. doc/restart.md
// shows the layout (h5dump -H).
#ifndef CELLO_OUTPUT_CHECKPOINT_FILE_H
#define CELLO_OUTPUT_CHECKPOINT_FILE_H

#include <cello/base/state_archive.h>

#include <cstdint>
#include <string>

namespace cello
{
  struct CheckpointHeader
  {
    /// 2: the checksum covers every entry; random motility's streams
    /// as counts.
    std::string   format = "cello checkpoint 2";
    std::string   version;
    std::string   scene;
    std::uint64_t checksum = 0;
  };

  /// The CRC-32 of the archive's entries (keys and values, in key order).
  std::uint64_t
  archive_checksum (const StateArchive &archive);

  /// Writes @p archive to @p path (via @p path.cello-tmp); RunError naming the
  /// file when it cannot.
  void
  write_checkpoint_file (const std::string      &path,
                         const StateArchive     &archive,
                         const CheckpointHeader &header);

  /// Reads a checkpoint; InputError naming the file when it is not one,
  /// is truncated, or its checksum does not match its contents.
  StateArchive
  read_checkpoint_file (const std::string &path, CheckpointHeader &header);
} // namespace cello

#endif
