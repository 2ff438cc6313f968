#include <cello/base/exceptions.h>
#include <cello/output/atomic_file.h>
#include <cello/output/output_folder.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace cello
{
  namespace
  {
    namespace fs = std::filesystem;

    constexpr const char *first_line = "cello output folder";

    // The temporary names cello's writers use beside a file: a .vtp's
    // appended section "X.appended.cello-tmp", an atomic write's
    // "X.cello-tmp" (the longer first: it ends like the other). Names no
    // user's file has, so that removing those of a listed file removes
    // nobody else's (a user's "summary.json.tmp" stays).
    const std::vector<std::string> temporary_suffixes = {".appended.cello-tmp",
                                                         ".cello-tmp"};

    std::string
    without_temporary_suffix (const std::string &name)
    {
      for (const auto &suffix : temporary_suffixes)
        if (name.size () > suffix.size () &&
            name.compare (name.size () - suffix.size (),
                          suffix.size (),
                          suffix) == 0)
          return name.substr (0, name.size () - suffix.size ());
      return name;
    }

    // A manifest's path stays inside its folder: relative, no "..", no
    // "." components, nothing empty.
    bool
    stays_inside (const std::string &relative)
    {
      if (relative.empty () || relative.front () == '/')
        return false;
      for (const auto &part : fs::path (relative))
        if (part == ".." || part == "." || part.empty ())
          return false;
      return true;
    }

    // Whether a path of the folder passes through a symbolic link (cello
    // then touches it not: the link may lead out of the folder).
    bool
    through_a_link (const fs::path &root, const std::string &relative)
    {
      std::error_code error;
      fs::path        at = root;
      const fs::path  rel (relative);
      for (auto part = rel.begin (); part != rel.end (); ++part)
        {
          if (std::next (part) == rel.end ())
            break;
          at /= *part;
          if (fs::is_symlink (at, error))
            return true;
        }
      return false;
    }

    // A listed file's temporaries and, with @p itself, the file: never
    // through a link (it may lead out of the folder).
    void
    remove_listed (const fs::path    &top,
                   const std::string &relative,
                   const bool         itself)
    {
      if (through_a_link (top, relative))
        return;
      std::error_code error;
      if (itself)
        fs::remove (top / relative, error);
      for (const auto &suffix : temporary_suffixes)
        fs::remove (top / (relative + suffix), error);
    }

    std::string
    new_run_id ()
    {
      // Unique enough to tell two runs apart, not a secret: the clock, the
      // process and the system's entropy, mixed.
      std::random_device entropy;
      std::uint64_t      x =
        std::uint64_t (
          std::chrono::system_clock::now ().time_since_epoch ().count ()) ^
        (std::uint64_t (getpid ()) << 32) ^ entropy () ^
        (std::uint64_t (entropy ()) << 32);
      x += 0x9e3779b97f4a7c15ULL;
      x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
      x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
      x ^= x >> 31;
      std::ostringstream text;
      text << std::hex;
      text.width (16);
      text.fill ('0');
      text << x;
      return text.str ();
    }

    // A name for the messages: "'X'", or "'X' and N more".
    std::string
    listed_example (const std::vector<std::string> &names)
    {
      std::string text = "'" + names.front () + "'";
      if (names.size () > 1)
        text += " and " + std::to_string (names.size () - 1) + " more";
      return text;
    }
  } // namespace


  bool
  OutputFolder::written_by_runs (const std::string &relative)
  {
    static const std::set<std::string> fixed = {"statistics.csv",
                                                "summary.json",
                                                "parameters.prm",
                                                "cells.pvd",
                                                "field.pvd",
                                                "cells.h5",
                                                "cells.xdmf",
                                                "field_samples.csv",
                                                "fit.csv",
                                                "fit.json",
                                                manifest_name};
    const std::string name = without_temporary_suffix (relative);
    // (The folders themselves reach here only as links, which would take
    // the run's files elsewhere.)
    if (fixed.count (name) > 0 || name == "vtk" || name == "checkpoints" ||
        name == "failure")
      return true;
    const auto starts = [] (const std::string &text, const char *head) {
      return text.rfind (head, 0) == 0;
    };
    // The frames (cells and field, any piece: cells_00003.vtp,
    // cells_00003_1.vtp, cells_00003.pvtp, field_00003.pvtu,
    // field_00003.1.vtu), the checkpoints, and the failure dumps (one per
    // rank under rank-R/).
    static const std::regex frame (
      "vtk/(cells|field)_[0-9]+([_.][0-9]+)?\\.(vtp|pvtp|vtu|pvtu)");
    static const std::regex checkpoint ("checkpoints/checkpoint_[0-9]+\\.h5");
    if (starts (name, "vtk/"))
      return std::regex_match (name, frame);
    if (starts (name, "checkpoints/"))
      return std::regex_match (name, checkpoint);
    if (!starts (name, "failure/"))
      return false;
    std::string inside = name.substr (8);
    if (starts (inside, "rank-") && inside.find ('/') != std::string::npos)
      inside = inside.substr (inside.find ('/') + 1);
    static const std::set<std::string> dumps = {"cells_failed.vtp",
                                                "cells_last_good.vtp",
                                                "state_last_good.csv",
                                                "field.h5"};
    return dumps.count (inside) > 0;
  }


  OutputFolder::Survey
  OutputFolder::survey (const std::string &directory)
  {
    Survey          s;
    std::error_code error;
    const fs::path  root (directory);
    s.exists = fs::is_directory (root, error);
    if (!s.exists)
      return s;
    const fs::path manifest = root / manifest_name;
    s.has_manifest          = fs::is_regular_file (manifest, error);
    // (A folder, or a link, where the manifest goes is no manifest and in
    // the way of one.)
    if (!s.has_manifest && fs::exists (fs::symlink_status (manifest, error)))
      s.foreign_at_cello_names.push_back (manifest_name);
    if (s.has_manifest)
      {
        std::ifstream in (manifest);
        std::string   line;
        unsigned int  number = 0;
        const auto    refuse = [&] (const std::string &why) {
          throw InputError (manifest.string () + ":" + std::to_string (number) +
                            ": " + why +
                            " (cello wrote no such manifest; remove the "
                               "folder yourself or choose another one)");
        };
        while (std::getline (in, line))
          {
            ++number;
            if (number == 1)
              {
                if (line != first_line)
                  refuse ("not a cello manifest");
                continue;
              }
            if (line.empty ())
              continue;
            const auto        space = line.find (' ');
            const std::string key   = line.substr (0, space);
            const std::string value =
              space == std::string::npos ? "" : line.substr (space + 1);
            if (key == "run")
              s.run_id = value;
            else if (key == "scene")
              s.scene = value;
            else if (key == "file" || key == "folder")
              {
                if (!stays_inside (value))
                  refuse ("'" + value + "' is not a path inside the folder");
                s.listed.insert (key == "folder" ? value + "/" : value);
              }
            else
              refuse ("unknown line '" + line + "'");
          }
        if (number == 0)
          refuse ("empty");
        if (s.run_id.empty ())
          refuse ("no 'run' line");
      }
    for (auto it = fs::recursive_directory_iterator (
           root,
           fs::directory_options::skip_permission_denied,
           error);
         !error && it != fs::recursive_directory_iterator ();
         it.increment (error))
      {
        if (it->is_directory (error) && !it->is_symlink (error))
          continue;
        const std::string relative =
          it->path ().lexically_relative (root).generic_string ();
        if (relative == manifest_name ||
            s.listed.count (without_temporary_suffix (relative)) > 0)
          continue;
        s.foreign.push_back (relative);
        if (written_by_runs (relative))
          s.foreign_at_cello_names.push_back (relative);
      }
    std::sort (s.foreign.begin (), s.foreign.end ());
    std::sort (s.foreign_at_cello_names.begin (),
               s.foreign_at_cello_names.end ());
    return s;
  }


  void
  OutputFolder::check_new_run (const std::string &directory,
                               const std::string &source,
                               const bool         share)
  {
    refuse_new_run (survey (directory), directory, source, share);
  }


  void
  OutputFolder::refuse_new_run (const Survey      &s,
                                const std::string &directory,
                                const std::string &source,
                                const bool         share)
  {
    if (!s.exists)
      return;
    const bool earlier_cello =
      std::find (s.foreign.begin (), s.foreign.end (), "summary.json") !=
      s.foreign.end ();
    if (!s.has_manifest && !s.foreign.empty () && !share)
      throw InputError (
        source + ": '" + directory + "' holds files no cello run wrote (" +
        listed_example (s.foreign) + ") and no " + manifest_name +
        (earlier_cello ? " (a run of a cello before manifests, perhaps: "
                         "remove the folder yourself)"
                       : "") +
        "; cello writes only into a new or empty folder or one of its own "
        "runs (give another --output, or --use-existing-folder to write "
        "beside those files, which cello then neither removes nor "
        "overwrites)");
    if (!s.foreign_at_cello_names.empty ())
      throw InputError (source + ": '" + directory + "' holds " +
                        listed_example (s.foreign_at_cello_names) +
                        ", where a run writes, but " +
                        (s.has_manifest
                           ? std::string ("its ") + manifest_name +
                               " does not list it (cello did not write it)"
                           : std::string ("no cello run wrote it")) +
                        "; move it away or give another --output");
  }


  void
  OutputFolder::check_restart (const std::string &directory,
                               const std::string &run_id,
                               const std::string &source)
  {
    refuse_restart (survey (directory), directory, run_id, source);
  }


  void
  OutputFolder::refuse_restart (const Survey      &s,
                                const std::string &directory,
                                const std::string &run_id,
                                const std::string &source)
  {
    if (!s.has_manifest)
      throw InputError (source + ": '" + directory +
                        "' is not the folder of the checkpoint's run (it " +
                        (s.exists ? "has no " + std::string (manifest_name)
                                  : std::string ("does not exist")) +
                        "); restart into the run's own folder");
    if (s.run_id != run_id)
      throw InputError (source + ": '" + directory + "' holds run " + s.run_id +
                        " (scene '" + s.scene +
                        "'), not the checkpoint's run " + run_id +
                        "; restart into the run's own folder");
  }


  void
  OutputFolder::start_new_run (const std::string &directory,
                               const std::string &scene,
                               const bool         share)
  {
    const Survey s = survey (directory);
    refuse_new_run (s, directory, "the output folder", share);
    root                         = directory;
    const fs::path           top = root;
    std::error_code          error;
    std::vector<std::string> folders;
    for (const auto &relative : s.listed)
      {
        if (relative.back () == '/')
          {
            if (!through_a_link (top, relative))
              folders.push_back (relative);
            continue;
          }
        remove_listed (top, relative, true);
      }
    // The deepest first; a folder that holds anything else stays.
    std::sort (folders.begin (),
               folders.end (),
               [] (const std::string &a, const std::string &b) {
                 return a.size () > b.size ();
               });
    for (const auto &relative : folders)
      fs::remove (top / relative, error);
    listed.clear ();
    id = new_run_id ();
    fs::create_directories (top, error);
    if (error)
      throw RunError ("cannot create output directory '" + directory +
                      "': " + error.message ());
    std::string scene_line = scene;
    std::replace (scene_line.begin (), scene_line.end (), '\n', ' ');
    write_file_atomically ((top / manifest_name).string (),
                           std::string (first_line) + "\nrun " + id +
                             "\nscene " + scene_line + "\n");
  }


  void
  OutputFolder::continue_run (
    const std::string                               &directory,
    const std::string                               &run_id,
    const std::function<bool (const std::string &)> &drop)
  {
    const Survey s = survey (directory);
    refuse_restart (s, directory, run_id, "the output folder");
    root                   = directory;
    id                     = run_id;
    const fs::path     top = root;
    std::ostringstream kept;
    kept << first_line << "\nrun " << s.run_id << "\nscene " << s.scene << "\n";
    listed.clear ();
    for (const auto &relative : s.listed)
      {
        const bool is_folder = relative.back () == '/';
        if (!is_folder && drop (relative))
          {
            remove_listed (top, relative, true);
            continue;
          }
        if (!is_folder)
          remove_listed (top, relative, false);
        listed.insert (relative);
        if (is_folder)
          kept << "folder " << relative.substr (0, relative.size () - 1)
               << "\n";
        else
          kept << "file " << relative << "\n";
      }
    write_file_atomically ((top / manifest_name).string (), kept.str ());
  }


  void
  OutputFolder::join (const std::string &directory, const std::string &run_id)
  {
    root = directory;
    id   = run_id;
    listed.clear ();
  }


  void
  OutputFolder::append (const std::string &line) const
  {
    if (root.empty ())
      throw std::logic_error ("a file named in an output folder not claimed");
    const std::string path = (fs::path (root) / manifest_name).string ();
    const int fd = open (path.c_str (), O_WRONLY | O_APPEND | O_CREAT, 0644);
    const std::string text = line + "\n";
    const bool written = fd >= 0 && write (fd, text.data (), text.size ()) ==
                                      static_cast<ssize_t> (text.size ());
    const int why = errno;
    if (fd >= 0)
      close (fd);
    if (!written)
      throw RunError ("cannot write '" + path + "': " + std::strerror (why));
  }


  void
  OutputFolder::record (const std::string &relative)
  {
    if (!listed.insert (relative).second)
      return;
    append ("file " + relative);
  }


  std::string
  OutputFolder::file (const std::string &relative)
  {
    record (relative);
    return (fs::path (root) / relative).string ();
  }


  std::string
  OutputFolder::folder (const std::string &relative)
  {
    const fs::path  full = fs::path (root) / relative;
    std::error_code error;
    if (fs::is_directory (full, error))
      return full.string ();
    // Each level cello makes is named, the outer first.
    fs::path made;
    for (const auto &part : fs::path (relative))
      {
        made /= part;
        if (fs::exists (fs::path (root) / made, error))
          continue;
        if (listed.insert (made.generic_string () + "/").second)
          append ("folder " + made.generic_string ());
        fs::create_directory (fs::path (root) / made, error);
        if (error)
          throw RunError ("cannot create '" +
                          (fs::path (root) / made).string () +
                          "': " + error.message ());
      }
    return full.string ();
  }
} // namespace cello
