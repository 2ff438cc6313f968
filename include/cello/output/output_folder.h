// A run's output folder and what in it is cello's. cello only ever removes
// or overwrites files it wrote itself: every file a run writes is named in
// the folder's manifest (cello-manifest.txt) before or as it is written,
// and a later run or a restart in the same folder removes only what the
// manifest lists. A folder that holds other files and no manifest is not
// cello's, and a run into it is refused unless the user says to share it
// (--use-existing-folder), which still removes nothing cello did not write.
//
// The manifest is lines of text, appended as files are written (one
// write(2) per line with O_APPEND, so that any MPI rank may add the files
// it writes and a killed run leaves every line before the last whole):
//
//   cello output folder
//   run <id>          (made when the run starts; its checkpoints keep it)
//   scene <name>
//   file <path>       (relative to the folder; its temporaries <path>.cello-tmp
//                     and <path>.appended.cello-tmp are cello's too)
//   folder <path>     (a folder cello made; removed only once empty)
#ifndef CELLO_OUTPUT_OUTPUT_FOLDER_H
#define CELLO_OUTPUT_OUTPUT_FOLDER_H

#include <functional>
#include <set>
#include <string>
#include <vector>

namespace cello
{
  class OutputFolder
  {
  public:
    static constexpr const char *manifest_name = "cello-manifest.txt";

    /// What a folder holds, as cello sees it (reads, writes nothing).
    struct Survey
    {
      bool                  exists       = false;
      bool                  has_manifest = false;
      std::string           run_id;
      std::string           scene;
      std::set<std::string> listed;
      /// Files (relative paths) that the manifest does not list, and
      /// among them those at names a run writes (which it would
      /// overwrite), in sorted order.
      std::vector<std::string> foreign, foreign_at_cello_names;
    };

    /// Reads @p directory's manifest (InputError for a manifest that is not
    /// cello's or names a path outside the folder) and lists what else
    /// is there.
    static Survey
    survey (const std::string &directory);

    /// Whether a run may write @p relative (a path in the folder): its
    /// fixed names and the frames, checkpoints and failure dumps.
    static bool
    written_by_runs (const std::string &relative);

    /**
     * Throws InputError (the message names @p source, where the folder
     * came from) unless a new run may use @p directory: it does not
     * exist, is empty, or has a manifest; or @p share is set. In every
     * case no file the manifest does not list may sit where a run writes.
     */
    static void
    check_new_run (const std::string &directory,
                   const std::string &source,
                   bool               share);

    /**
     * Throws InputError unless @p directory is the folder of run @p run_id
     * (its manifest says so): where a restart of that run's checkpoint
     * may write.
     */
    static void
    check_restart (const std::string &directory,
                   const std::string &run_id,
                   const std::string &source);

    /// A new run in @p directory (checked by check_new_run): removes every
    /// file an earlier run listed, then starts a manifest with a new run
    /// id. Only the output rank calls it.
    void
    start_new_run (const std::string &directory,
                   const std::string &scene,
                   bool               share);

    /// A restart of run @p run_id: removes the listed files for which
    /// @p drop says so and rewrites the manifest without them. Only the
    /// output rank calls it.
    void
    continue_run (const std::string                               &directory,
                  const std::string                               &run_id,
                  const std::function<bool (const std::string &)> &drop);

    /// On ranks other than the output rank: the folder the output rank
    /// claimed, to add the files they write.
    void
    join (const std::string &directory, const std::string &run_id);

    /// The full path of @p relative, named in the manifest first (once).
    std::string
    file (const std::string &relative);

    /// Names @p relative in the manifest (once): a file another writer
    /// made, or will make.
    void
    record (const std::string &relative);

    /// Makes folder @p relative (and names it, when cello made it); its
    /// full path.
    std::string
    folder (const std::string &relative);

    /// Whether the manifest names @p relative (this run's or, kept by a
    /// restart, the checkpoint's run's).
    bool
    lists (const std::string &relative) const
    {
      return listed.count (relative) > 0;
    }

    const std::string &
    run_id () const
    {
      return id;
    }

    const std::string &
    path () const
    {
      return root;
    }

  private:
    /// The checks of check_new_run and check_restart on a folder surveyed
    /// once (the claim then works from the same survey).
    static void
    refuse_new_run (const Survey      &s,
                    const std::string &directory,
                    const std::string &source,
                    bool               share);
    static void
    refuse_restart (const Survey      &s,
                    const std::string &directory,
                    const std::string &run_id,
                    const std::string &source);

    void
    append (const std::string &line) const;

    std::string           root;
    std::string           id;
    std::set<std::string> listed;
  };
} // namespace cello

#endif
