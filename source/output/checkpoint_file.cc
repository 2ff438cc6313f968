#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>
#include <cello/output/checkpoint_file.h>

#include <hdf5.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace cello
{
  namespace
  {
    // zlib's crc32() given a null buffer returns the initial value: an
    // empty entry (whose data() may be null) must add nothing, not reset
    // the sum (format 1 did, so its checksum covered only the entries
    // after the last empty one).
    void
    crc (uLong &sum, const void *data, const std::size_t size)
    {
      if (size == 0)
        return;
      sum = crc32_z (sum, static_cast<const Bytef *> (data), size);
    }

    // Closes an HDF5 handle when it goes out of scope.
    struct Handle
    {
      hid_t id;
      herr_t (*close) (hid_t);
      ~Handle ()
      {
        if (id >= 0)
          close (id);
      }
    };

    hid_t
    string_type ()
    {
      const hid_t type = H5Tcopy (H5T_C_S1);
      H5Tset_size (type, H5T_VARIABLE);
      H5Tset_cset (type, H5T_CSET_UTF8);
      return type;
    }

    void
    write_dataset (const hid_t        file,
                   const hid_t        links,
                   const std::string &key,
                   const hid_t        type,
                   const hsize_t      n,
                   const void        *data,
                   const std::string &path)
    {
      Handle space{H5Screate_simple (1, &n, nullptr), H5Sclose};
      Handle set{H5Dcreate2 (file,
                             key.c_str (),
                             type,
                             space.id,
                             links,
                             H5P_DEFAULT,
                             H5P_DEFAULT),
                 H5Dclose};
      if (set.id < 0 ||
          (n > 0 &&
           H5Dwrite (set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        throw RunError ("cannot write '" + path + "' (entry " + key + ")");
    }

    void
    write_text (const hid_t        where,
                const hid_t        links,
                const std::string &key,
                const std::string &text,
                const bool         attribute,
                const std::string &path)
    {
      Handle       type{string_type (), H5Tclose};
      Handle       space{H5Screate (H5S_SCALAR), H5Sclose};
      const char  *data = text.c_str ();
      const hid_t  id   = attribute ? H5Acreate2 (where,
                                               key.c_str (),
                                               type.id,
                                               space.id,
                                               H5P_DEFAULT,
                                               H5P_DEFAULT)
                                    : H5Dcreate2 (where,
                                               key.c_str (),
                                               type.id,
                                               space.id,
                                               links,
                                               H5P_DEFAULT,
                                               H5P_DEFAULT);
      Handle       object{id, attribute ? H5Aclose : H5Dclose};
      const herr_t status =
        id < 0 ? -1
        : attribute
          ? H5Awrite (id, type.id, &data)
          : H5Dwrite (id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, &data);
      if (status < 0)
        throw RunError ("cannot write '" + path + "' (entry " + key + ")");
    }

    std::string
    read_string (const hid_t id, const bool attribute)
    {
      Handle       type{string_type (), H5Tclose};
      char        *data = nullptr;
      const herr_t status =
        attribute ? H5Aread (id, type.id, &data)
                  : H5Dread (id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, &data);
      if (status < 0 || data == nullptr)
        return "";
      std::string text (data);
      H5free_memory (data);
      return text;
    }

    struct Reading
    {
      StateArchive *archive;
      std::string   error;
    };

    // Every dataset below the root, by its path.
    herr_t
    read_entry (const hid_t root,
                const char *name,
                const H5L_info_t *,
                void *data)
    {
      auto &reading = *static_cast<Reading *> (data);
      hid_t set     = H5Dopen2 (root, name, H5P_DEFAULT);
      if (set < 0)
        return 0; // a group
      Handle      set_handle{set, H5Dclose};
      Handle      type{H5Dget_type (set), H5Tclose};
      Handle      space{H5Dget_space (set), H5Sclose};
      const auto  kind = H5Tget_class (type.id);
      std::string key (name);
      if (kind == H5T_STRING)
        {
          reading.archive->put (key, read_string (set, false));
          return 0;
        }
      const hssize_t n = H5Sget_simple_extent_npoints (space.id);
      if (n < 0)
        {
          reading.error = "entry " + key + " cannot be read";
          return -1;
        }
      // A numeric entry, read as float64 or as uint64.
      const auto numbers = [&] (auto zero, const hid_t memory_type) {
        std::vector<decltype (zero)> values (static_cast<std::size_t> (n));
        if (n > 0 && H5Dread (set,
                              memory_type,
                              H5S_ALL,
                              H5S_ALL,
                              H5P_DEFAULT,
                              values.data ()) < 0)
          {
            reading.error = "entry " + key + " cannot be read";
            return false;
          }
        reading.archive->put (key, std::move (values));
        return true;
      };
      if (kind == H5T_FLOAT && !numbers (0.0, H5T_NATIVE_DOUBLE))
        return -1;
      if (kind == H5T_INTEGER &&
          !numbers (std::uint64_t (0), H5T_NATIVE_UINT64))
        return -1;
      return 0;
    }
  } // namespace


  std::uint64_t
  archive_checksum (const StateArchive &archive)
  {
    uLong sum = crc32 (0, Z_NULL, 0);
    for (const auto &[key, values] : archive.reals)
      {
        crc (sum, key.data (), key.size ());
        crc (sum, values.data (), values.size () * sizeof (double));
      }
    for (const auto &[key, values] : archive.integers)
      {
        crc (sum, key.data (), key.size ());
        crc (sum, values.data (), values.size () * sizeof (std::uint64_t));
      }
    for (const auto &[key, text] : archive.texts)
      {
        crc (sum, key.data (), key.size ());
        crc (sum, text.data (), text.size ());
      }
    return sum;
  }


  void
  write_checkpoint_file (const std::string      &path,
                         const StateArchive     &archive,
                         const CheckpointHeader &header)
  {
    H5Eset_auto2 (H5E_DEFAULT, nullptr, nullptr);
    const std::string temporary = path + ".cello-tmp";
    {
      Handle file{
        H5Fcreate (temporary.c_str (), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
        H5Fclose};
      if (file.id < 0)
        throw RunError ("cannot write '" + temporary + "'");
      Handle links{H5Pcreate (H5P_LINK_CREATE), H5Pclose};
      H5Pset_create_intermediate_group (links.id, 1);
      for (const auto &[key, values] : archive.reals)
        write_dataset (file.id,
                       links.id,
                       key,
                       H5T_NATIVE_DOUBLE,
                       values.size (),
                       values.data (),
                       temporary);
      for (const auto &[key, values] : archive.integers)
        write_dataset (file.id,
                       links.id,
                       key,
                       H5T_NATIVE_UINT64,
                       values.size (),
                       values.data (),
                       temporary);
      for (const auto &[key, text] : archive.texts)
        write_text (file.id, links.id, key, text, false, temporary);
      write_text (file.id, links.id, "format", header.format, true, temporary);
      write_text (file.id,
                  links.id,
                  "cello version",
                  header.version,
                  true,
                  temporary);
      write_text (file.id, links.id, "scene", header.scene, true, temporary);
      const std::uint64_t sum = archive_checksum (archive);
      Handle              space{H5Screate (H5S_SCALAR), H5Sclose};
      Handle              attribute{H5Acreate2 (file.id,
                                   "checksum",
                                   H5T_STD_U64LE,
                                   space.id,
                                   H5P_DEFAULT,
                                   H5P_DEFAULT),
                       H5Aclose};
      if (attribute.id < 0 ||
          H5Awrite (attribute.id, H5T_NATIVE_UINT64, &sum) < 0 ||
          H5Fflush (file.id, H5F_SCOPE_GLOBAL) < 0)
        throw RunError ("cannot write '" + temporary + "'");
    }
    if (std::rename (temporary.c_str (), path.c_str ()) != 0)
      throw RunError ("cannot write '" + path + "': " + std::strerror (errno));
  }


  StateArchive
  read_checkpoint_file (const std::string &path, CheckpointHeader &header)
  {
    check_input_file (path, "checkpoint", std::uintmax_t (1) << 40);
    H5Eset_auto2 (H5E_DEFAULT, nullptr, nullptr);
    if (H5Fis_hdf5 (path.c_str ()) <= 0)
      throw InputError (path +
                        ": not an HDF5 file (a cello checkpoint is one)");
    Handle file{H5Fopen (path.c_str (), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    if (file.id < 0)
      throw InputError (path + ": cannot be opened as HDF5 (truncated?)");
    const auto attribute_text = [&] (const char *name) {
      Handle a{H5Aopen (file.id, name, H5P_DEFAULT), H5Aclose};
      return a.id < 0 ? std::string () : read_string (a.id, true);
    };
    header.format  = attribute_text ("format");
    header.version = attribute_text ("cello version");
    header.scene   = attribute_text ("scene");
    if (header.format != CheckpointHeader ().format)
      throw InputError (path + ": not a cello checkpoint (format '" +
                        header.format + "', expected '" +
                        CheckpointHeader ().format + "')");
    {
      Handle a{H5Aopen (file.id, "checksum", H5P_DEFAULT), H5Aclose};
      if (a.id < 0 || H5Aread (a.id, H5T_NATIVE_UINT64, &header.checksum) < 0)
        throw InputError (path + ": the checkpoint has no checksum");
    }
    StateArchive archive;
    Reading      reading{&archive, ""};
    if (H5Lvisit (file.id, H5_INDEX_NAME, H5_ITER_INC, read_entry, &reading) <
        0)
      throw InputError (
        path + ": corrupted checkpoint (" +
        (reading.error.empty () ? "unreadable" : reading.error) + ")");
    if (archive_checksum (archive) != header.checksum)
      throw InputError (path + ": corrupted checkpoint: its checksum does not "
                               "match its contents");
    return archive;
  }
} // namespace cello
