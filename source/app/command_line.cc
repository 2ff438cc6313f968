#include <cello/app/command_line.h>
#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>
#include <cello/base/spelling.h>
#include <cello/base/version.h>
#include <cello/field/interface.h>
#include <cello/output/atomic_file.h>
#include <cello/output/checkpoint_file.h>
#include <cello/output/output_folder.h>
#include <cello/scenes/fit.h>
#include <cello/scenes/interruption.h>
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#ifdef _OPENMP
#  include <omp.h>
#endif

#include <chrono>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace cello
{
  namespace
  {
    /**
     * Refuses, before anything runs, an output directory the run could not
     * write: one that is a file, or one whose nearest existing parent is
     * not a writable directory. @p source names where it came from.
     */
    void
    check_output_directory (const std::string &directory,
                            const std::string &source)
    {
      namespace fs = std::filesystem;
      std::error_code error;
      fs::path        path = fs::absolute (directory, error);
      if (fs::exists (path, error) && !fs::is_directory (path, error))
        throw InputError (source + ": '" + directory +
                          "' is a file, not a directory");
      if (fs::is_symlink (fs::symlink_status (path, error)) &&
          !fs::exists (path, error))
        throw InputError (source + ": '" + directory + "' is a link to '" +
                          fs::read_symlink (path, error).string () +
                          "', which does not exist");
      while (!path.empty () && !fs::exists (path, error))
        path = path.parent_path ();
      // Whether a file can be made there, by making one (and removing it):
      // permissions alone do not say it for root or a read-only mount.
      std::string why = path.empty () ? "no parent exists" : "";
      if (why.empty () && !fs::is_directory (path, error))
        why = "'" + path.string () + "' is not a directory";
      if (why.empty ())
        {
          const std::string probe =
            (path / (".cello-write-test-" + std::to_string (getpid ())))
              .string ();
          const int fd =
            open (probe.c_str (), O_CREAT | O_EXCL | O_WRONLY, 0600);
          if (fd < 0)
            why = "'" + path.string () + "': " + std::strerror (errno);
          else
            {
              close (fd);
              unlink (probe.c_str ());
            }
        }
      if (!why.empty ())
        throw InputError (source + ": cannot write '" + directory + "' (" +
                          why + ")");
    }

    // The estimate of Scene::load, one line: --check and every run print it.
    std::string
    estimate_line (const Scene &scene)
    {
      const ResourceEstimate &e = scene.estimate;
      std::ostringstream      line;
      line.precision (3);
      line << "estimated peak memory " << describe_bytes (e.peak_bytes ())
           << ", " << (e.node_steps_bound ? "up to " : "") << e.node_steps
           << " node-steps";
      if (e.field_dofs > 0)
        line << ", " << e.field_dof_steps << " field DoF-steps ("
             << e.field_dofs << " DoFs)";
      line << ", output about " << describe_bytes (e.disk_bytes ());
      return line.str ();
    }

    // The output folder a new run would use, and who said so, for the
    // messages.
    struct OutputChoice
    {
      std::string directory, source;
      bool        from_name = false; ///< output/<Scene/Name>
    };

    OutputChoice
    output_of (const Scene &scene, const std::string &output)
    {
      if (!output.empty ())
        return {output, "--output", false};
      const ParameterValues o = scene.values.section ("Output");
      if (o.get ("Directory").empty ())
        return {scene.settings.output.directory,
                "Scene/Name (the output directory " +
                  scene.settings.output.directory + ")",
                true};
      return {scene.settings.output.directory,
              o.origin ("Directory").describe () + ": entry 'Output/Directory'",
              false};
    }

    // The space free for a new user on the file system that holds
    // @p directory (or its nearest existing parent), bytes; 0 if unknown.
    double
    free_bytes (const std::string &directory)
    {
      namespace fs = std::filesystem;
      std::error_code error;
      fs::path        path = fs::absolute (directory, error);
      while (!path.empty () && !fs::exists (path, error))
        path = path.parent_path ();
      const fs::space_info space = fs::space (path, error);
      return error ? 0.0 : double (space.available);
    }

    /**
     * Refuses a new run whose output cannot fit: on the file system of
     * @p directory, or within Scene/Disk limit. The message names the
     * entry that drives the largest part.
     */
    void
    check_disk (const Scene &scene, const std::string &directory)
    {
      const ResourceEstimate &e = scene.estimate;
      const double given        = scene.values.get_double ("Scene/Disk limit");
      const double limit = given > 0 ? given * 1e9 : free_bytes (directory);
      if (!(limit > 0) || e.disk_bytes () <= limit)
        return;
      // What comes once per output time (frames and rows) is the output
      // interval's; the rest the checkpoints', the samples' or the cells'.
      const double per_output =
        e.frame_bytes + e.field_frame_bytes + e.statistics_bytes;
      const double      rest = e.other_output_bytes;
      const std::string entry =
        per_output >= e.checkpoint_bytes && per_output >= rest
          ? "Scene/Output interval"
        : e.checkpoint_bytes >= rest
          ? (scene.settings.output.checkpoint_every > 0
               ? "Output/Checkpoints kept"
               : "Cells/Number of cells")
        : scene.settings.output.field_samples > 0 ? "Output/Field samples"
                                                  : "Cells/Number of cells";
      std::ostringstream parts;
      parts << short_number (e.frames) << " frames of "
            << short_number (e.nodes)
            << " nodes = " << describe_bytes (e.frame_bytes);
      if (e.field_frame_bytes > 0)
        parts << ", the field's frames "
              << describe_bytes (e.field_frame_bytes);
      parts << ", checkpoints " << describe_bytes (e.checkpoint_bytes)
            << ", statistics and the rest "
            << describe_bytes (e.statistics_bytes + e.other_output_bytes);
      scene.values.fail (
        entry,
        "the run would write about " + describe_bytes (e.disk_bytes ()) + " (" +
          parts.str () + "), more than the " + describe_bytes (limit) +
          (given > 0 ? " of Scene/Disk limit"
                     : " free where it writes ('" + directory + "')") +
          "; write less often, fewer checkpoints or fewer cells, or give "
          "another --output");
    }

    /**
     * Refuses, before anything runs, an output folder a run may not use:
     * one it cannot write; output/<Scene/Name> that leads out of output/
     * by a symbolic link; a folder of another's files (OutputFolder), for
     * a new run; one that holds a file the scene reads where the run
     * writes.
     */
    void
    check_output_of (const Scene       &scene,
                     const std::string &output,
                     const bool         new_run,
                     const bool         share)
    {
      namespace fs              = std::filesystem;
      const OutputChoice choice = output_of (scene, output);
      check_output_directory (choice.directory, choice.source);
      std::error_code error;
      const fs::path  folder = fs::weakly_canonical (choice.directory, error);
      if (choice.from_name)
        {
          const fs::path top = fs::weakly_canonical ("output", error);
          if (folder.parent_path () != top)
            throw InputError (choice.source + " leads to '" + folder.string () +
                              "', outside output/ (a symbolic link); give "
                              "--output or Output/Directory to write there");
        }
      if (new_run)
        {
          OutputFolder::check_new_run (choice.directory, choice.source, share);
          check_disk (scene, choice.directory);
        }
      for (const auto &input : scene.input_files)
        {
          const fs::path    file = fs::weakly_canonical (input.path, error);
          const std::string relative =
            fs::relative (file, folder, error).generic_string ();
          if (!error && !relative.empty () && relative.rfind ("..", 0) != 0 &&
              OutputFolder::written_by_runs (relative))
            throw InputError (
              choice.source + ": the " + input.kind + " file '" + input.path +
              "' is the run's own '" + relative + "', which a run into '" +
              choice.directory +
              "' replaces; copy it elsewhere first or give another --output");
        }
    }

    // Every entry "Section/Entry" → value of a --print-parameters json text.
    void
    flatten_parameters (const nlohmann::json               &node,
                        const std::string                  &path,
                        std::map<std::string, std::string> &entries)
    {
      for (auto it = node.begin (); it != node.end (); ++it)
        {
          if (!it.value ().is_object ())
            continue;
          const std::string key =
            path.empty () ? it.key () : path + "/" + it.key ();
          if (it.value ().contains ("value") &&
              it.value ()["value"].is_string ())
            entries[key] = it.value ()["value"].get<std::string> ();
          else
            flatten_parameters (it.value (), key, entries);
        }
    }

    // What may change on a restart: the end time, and the output.
    bool
    changeable_on_restart (const std::string &entry)
    {
      return entry == "Scene/End time" || entry.rfind ("Output/", 0) == 0;
    }

    void
    check_restart_parameters (const std::string                        &file,
                              const std::map<std::string, std::string> &saved,
                              const Scene                              &scene)
    {
      std::ostringstream now;
      print_parameters (scene.schema,
                        &scene.values,
                        ParameterFormat::json,
                        now);
      std::map<std::string, std::string> current;
      flatten_parameters (nlohmann::json::parse (now.str ()), "", current);
      for (const auto &[entry, value] : current)
        {
          const auto        it = saved.find (entry);
          const std::string before =
            it == saved.end () ? "(unset)" : it->second;
          if (before != value && !changeable_on_restart (entry))
            throw InputError (file + ": " + entry + " = '" + value +
                              "' differs from the checkpoint's '" + before +
                              "'; a restart may change Scene/End time and "
                              "Output entries only (the scene file " +
                              scene.prm_file + " may have been edited)");
        }
    }

    const char *usage_text =
      "usage: cello SCENE.prm [--set \"Section/Entry=value\"]... "
      "[--output DIR] [--use-existing-folder] [--quiet] [--threads N]\n"
      "       cello --restart CHECKPOINT.h5 [--set ...]... [--output RUN_DIR]\n"
      "       cello --check SCENE.prm [--set ...]...\n"
      "       cello --print-output-directory SCENE.prm [--set ...] "
      "[--output DIR]\n"
      "       cello fit SCENE.prm DATA.csv [--set ...]... [--output DIR]\n"
      "       cello --print-parameters [prm|json|md]\n"
      "       cello --help | --version\n";

    const char *help_text =
      "\n"
      "cello simulates living cells as physical objects: closed triangulated\n"
      "surfaces with shape memory, exact incompressibility and contacts,\n"
      "migrating in a chemoattractant field solved with deal.II.\n"
      "\n"
      "  SCENE.prm            run the scene; output goes to output/<name>/\n"
      "  --set S/E=V          override entry E of section S (repeatable)\n"
      "  --output DIR         write the output into DIR instead: a new or\n"
      "                       empty folder, or one a cello run wrote (its\n"
      "                       cello-manifest.txt lists the files cello\n"
      "                       removes or overwrites; no others)\n"
      "  --use-existing-folder  write into a folder of other files, beside\n"
      "                       them (cello removes and overwrites none)\n"
      "  --quiet              no progress line and no closing report\n"
      "  --threads N          threads for the per-cell mechanics (default 1);\n"
      "                       results are bit-identical for any N\n"
      "  --max-steps N        stop after N steps, status 'step limit' in\n"
      "                       summary.json (a testing aid)\n"
      "  --restart FILE       continue the run a checkpoint (Output/Checkpoint\n"
      "                       interval) saved, in the run folder that holds\n"
      "                       it (or --output, the same run's), bit for bit;\n"
      "                       --set may change Scene/End time and Output\n"
      "                       entries only; a changed mesh or other input\n"
      "                       file is refused\n"
      "  --check              read and validate the scene (meshes included),\n"
      "                       print the estimated memory and work, run\n"
      "                       nothing, write nothing\n"
      "  --print-output-directory  where a run of the scene would write\n"
      "  --print-parameters   every entry with its default, allowed values,\n"
      "                       unit and documentation (prm, json or md)\n"
      "  fit                  estimate Fit/Parameter (k_elas by default) from\n"
      "                       DATA.csv (load, observable) with Brent's method;\n"
      "                       writes fit.json and fit.csv\n"
      "  --version            the version\n"
      "\n"
      "Exit status: 0 done, 1 bad input, 2 the run stopped, 3 internal "
      "error, 4 interrupted (SIGINT, SIGTERM).\n";

    struct Options
    {
      std::string              prm_file;
      std::vector<std::string> overrides;
      std::string              output;
      std::string              print_format;
      bool                     print_directory = false;
      bool                     fit             = false;
      std::string              data_file;
      std::string              restart;
      int                      threads   = 1;
      unsigned long            max_steps = 0;
      bool quiet = false, check = false, help = false, version = false,
           print = false, share_folder = false;
    };

    // A whole number of at most @p largest, in decimal digits only (no
    // sign, blank, exponent or fraction), or -1.
    long long
    whole_number (const std::string &text, const long long largest)
    {
      if (text.empty () || text.size () > 18 ||
          text.find_first_not_of ("0123456789") != std::string::npos)
        return -1;
      const long long n = std::stoll (text);
      return n <= largest ? n : -1;
    }

    Options
    parse (const int argc, const char *const *argv)
    {
      const std::vector<std::string> known = {"--set",
                                              "--output",
                                              "--quiet",
                                              "--threads",
                                              "--max-steps",
                                              "--restart",
                                              "--use-existing-folder",
                                              "--check",
                                              "--print-parameters",
                                              "--print-output-directory",
                                              "--help",
                                              "--version"};
      Options                        o;
      // An option that takes one value, given twice, would leave one of
      // them unused without a word.
      std::set<std::string> given;
      for (int i = 1; i < argc; ++i)
        {
          const std::string arg      = argv[i];
          const auto        value_of = [&] (const std::string &option) {
            if (option != "--set" && !given.insert (option).second)
              throw InputError (option + " is given twice (it takes one "
                                                "value)");
            if (arg.size () > option.size () && arg[option.size ()] == '=')
              return arg.substr (option.size () + 1);
            if (i + 1 >= argc)
              throw InputError (option + " needs a value");
            // The next argument is an option, not this one's value (write
            // --output=--quiet for a folder of that name).
            const std::string next = argv[i + 1];
            if (next.rfind ("--", 0) == 0 && option != "--set")
              throw InputError (
                option + " needs a value (the next argument, '" +
                abbreviated (next) + "', is an option; write " + option + "=" +
                abbreviated (next) + " if you mean it as the value)");
            ++i;
            return next;
          };
          const auto is = [&] (const std::string &option) {
            return arg == option || arg.rfind (option + "=", 0) == 0;
          };
          if (is ("--set"))
            o.overrides.push_back (value_of ("--set"));
          else if (is ("--output"))
            {
              o.output = value_of ("--output");
              if (o.output.empty ())
                throw InputError ("--output needs a directory (it was given "
                                  "an empty one)");
            }
          else if (arg == "--quiet")
            o.quiet = true;
          else if (is ("--threads"))
            {
              const std::string text = value_of ("--threads");
              const long long   n    = whole_number (text, 1024);
              if (n < 1)
                throw InputError ("--threads " + abbreviated (text) +
                                  ": expected a whole number from 1 to 1024");
              o.threads = int (n);
            }
          else if (is ("--max-steps"))
            {
              const std::string text = value_of ("--max-steps");
              // (A step count beyond 1e15 is no run of this machine.)
              const long long n = whole_number (text, 1000000000000000LL);
              if (n < 1)
                throw InputError ("--max-steps " + abbreviated (text) +
                                  ": expected a whole number from 1 to "
                                  "1e15");
              o.max_steps = static_cast<unsigned long> (n);
            }
          else if (is ("--restart"))
            {
              o.restart = value_of ("--restart");
              if (o.restart.empty ())
                throw InputError ("--restart needs a checkpoint file (it was "
                                  "given an empty name)");
            }
          else if (arg == "--check")
            o.check = true;
          else if (arg == "--use-existing-folder")
            o.share_folder = true;
          else if (arg == "--print-output-directory")
            o.print_directory = true;
          else if (arg == "--help" || arg == "-h")
            o.help = true;
          else if (arg == "--version")
            o.version = true;
          else if (arg == "--print-parameters")
            {
              o.print        = true;
              o.print_format = "prm";
              if (i + 1 < argc && argv[i + 1][0] != '-')
                o.print_format = argv[++i];
            }
          else if (arg.rfind ("--print-parameters=", 0) == 0)
            {
              o.print        = true;
              o.print_format = arg.substr (19);
            }
          else if (arg == "fit" && i == 1)
            o.fit = true;
          else if (o.fit && !o.prm_file.empty () && o.data_file.empty () &&
                   !arg.empty () && arg[0] != '-')
            o.data_file = arg;
          else if (!arg.empty () && arg[0] == '-')
            throw InputError ("unknown option '" + abbreviated (arg) + "'" +
                              did_you_mean (arg, known) + "\n" + usage_text);
          else if (arg.empty ())
            throw InputError ("an empty argument (where a scene file or an "
                              "option was expected)");
          else if (o.prm_file.empty ())
            o.prm_file = arg;
          else
            throw InputError ("more than one parameter file ('" +
                              abbreviated (o.prm_file) + "' and '" +
                              abbreviated (arg) + "')\n" + usage_text);
        }
      if ((o.version || o.print) &&
          (!o.prm_file.empty () || !o.overrides.empty () ||
           !o.output.empty () || !o.restart.empty () || o.check || o.fit ||
           o.print_directory || (o.version && o.print)))
        throw InputError (
          std::string (o.version ? "--version" : "--print-parameters") +
          " takes no scene, option or other argument"
          " (it was given " +
          (o.prm_file.empty () ? std::string ("an option")
                               : "'" + abbreviated (o.prm_file) + "'") +
          ")");
      if (o.fit && o.restart.size () > 0)
        throw InputError ("cello fit takes no --restart (a fit runs its "
                          "scene from the start for every evaluation)");
      if (o.print_directory && !o.restart.empty ())
        throw InputError ("--print-output-directory takes a scene file, not "
                          "--restart (a restart continues in its run's "
                          "folder)");
      return o;
    }

    int
    run_fit (const Options &o, std::ostream &out, std::ostream &err)
    {
      if (o.data_file.empty ())
        throw InputError (std::string ("cello fit needs a data file\n") +
                          usage_text);
      std::vector<std::string> notes;
      const Scene scene = Scene::load (o.prm_file, o.overrides, notes);
      for (const auto &note : notes)
        err << "cello: note: " << printable (note, false) << "\n";
      const std::string directory =
        o.output.empty () ? scene.settings.output.directory + "-fit" : o.output;
      const std::string source =
        o.output.empty () ? "the fit's output directory" : "--output";
      check_output_directory (directory, source);
      OutputFolder::check_new_run (directory, source, o.share_folder);
      std::ostringstream log;
      const FitResult    r = fit_scene_parameter (o.prm_file,
                                               o.overrides,
                                               o.data_file,
                                               o.quiet ? log : out);

      OutputFolder folder;
      folder.start_new_run (directory, scene.settings.name, o.share_folder);
      std::ostringstream csv;
      csv.precision (12);
      csv << "load,measured,simulated\n";
      for (std::size_t i = 0; i < r.loads.size (); ++i)
        csv << r.loads[i] << "," << r.measured[i] << "," << r.simulated[i]
            << "\n";
      write_file_atomically (folder.file ("fit.csv"), csv.str ());
      nlohmann::ordered_json j;
      j["scene"]            = scene.settings.name;
      j["data"]             = o.data_file;
      j["parameter"]        = r.parameter;
      j["fitted value"]     = r.value;
      j["standard error"]   = r.standard_error;
      j["rms residual"]     = r.rms_residual;
      j["observable"]       = scene.values.get ("Fit/Observable");
      j["simulated curves"] = r.evaluations;
      j["determined"]       = r.not_determined.empty ();
      if (!r.not_determined.empty ())
        j["not determined because"] = r.not_determined;
      write_file_atomically (
        folder.file ("fit.json"),
        j.dump (2, ' ', false, nlohmann::json::error_handler_t::replace) +
          "\n");
      if (!r.not_determined.empty ())
        {
          err << "cello fit: the data do not determine " << r.parameter << ": "
              << r.not_determined << "; " << directory << "/fit.json says so\n";
          return exit_run_failed;
        }
      if (!o.quiet)
        out << "cello fit: " << r.parameter << " = " << r.value << " ± "
            << r.standard_error << " (rms residual " << r.rms_residual
            << " after " << r.evaluations << " curves); " << directory
            << "/fit.json\n";
      return exit_success;
    }

    // What a run starts from: the scene file and the --set list, and for
    // a restart the checkpoint, whose scene, --set list (then the new
    // one, which may change what can change mid-run only) and run folder
    // these are.
    struct RunInputs
    {
      std::string              prm_file;
      std::vector<std::string> overrides;
      StateArchive             checkpoint;
      std::string              restart_directory;
    };

    // The folder a checkpoint continues in: --output, or the run folder
    // that holds it (DIR/checkpoints/checkpoint_N.h5), which must be the
    // checkpoint's run's by its manifest.
    std::string
    restart_folder (const Options &o, const StateArchive &checkpoint)
    {
      namespace fs          = std::filesystem;
      const std::string run = checkpoint.get_text ("scene/run id");
      if (!o.output.empty ())
        {
          OutputFolder::check_restart (o.output, run, "--output");
          return o.output;
        }
      const fs::path holder = fs::path (o.restart).parent_path ();
      if (holder.filename () != "checkpoints")
        throw InputError ("--restart " + o.restart +
                          ": the checkpoint is not in a run folder's "
                          "checkpoints/; give --output with the run's folder");
      const std::string folder =
        holder.has_parent_path () ? holder.parent_path ().string () : ".";
      OutputFolder::check_restart (folder,
                                   run,
                                   "--restart " + o.restart +
                                     " (its run folder)");
      return folder;
    }

    RunInputs
    run_inputs (const Options &o)
    {
      namespace fs = std::filesystem;
      std::error_code error_code;
      RunInputs       in{o.prm_file, o.overrides, {}, {}};
      if (o.restart.empty ())
        return in;
      CheckpointHeader header;
      in.checkpoint = read_checkpoint_file (o.restart, header);
      if (header.version != version_string ())
        throw InputError (o.restart + ": written by cello " + header.version +
                          "; this is cello " + version_string () +
                          " (continue it with the version that wrote it)");
      in.restart_directory = restart_folder (o, in.checkpoint);
      // What the restart appends to must be there (else it would go on
      // with the rows before the checkpoint lost).
      if (!fs::is_regular_file (fs::path (in.restart_directory) /
                                  "statistics.csv",
                                error_code))
        throw InputError ("--restart " + o.restart + ": its run folder '" +
                          in.restart_directory +
                          "' has no statistics.csv to continue (a restart "
                          "goes on with the run's own files)");
      // The scene file where it was, or, if it is not there, where it lies
      // from the run folder (the project and its runs moved together).
      const std::string then = in.checkpoint.get_text ("scene/parameter file");
      const fs::path    from_run =
        fs::path (in.restart_directory) /
        in.checkpoint.get_text ("scene/parameter file from the run folder");
      std::error_code error;
      in.prm_file = fs::exists (then, error) || !fs::exists (from_run, error)
                      ? then
                      : from_run.lexically_normal ().string ();
      in.overrides.clear ();
      std::istringstream saved (in.checkpoint.get_text ("scene/overrides"));
      for (std::string line; std::getline (saved, line);)
        if (!line.empty ())
          in.overrides.push_back (line);
      in.overrides.insert (in.overrides.end (),
                           o.overrides.begin (),
                           o.overrides.end ());
      return in;
    }

    /**
     * A restart is the same run or it is refused: every file the scene
     * read (meshes, links, the substrate; not the scene files, whose
     * entries check_restart_parameters compares) with the content the
     * checkpoint's run read, and an end (Scene/End time, --max-steps) not
     * before the checkpoint's step.
     */
    void
    check_restart_identity (const Options      &o,
                            const StateArchive &checkpoint,
                            const std::map<std::string, std::string> &saved,
                            const Scene                              &scene,
                            std::vector<std::string>                 &notes)
    {
      const auto is_input = [] (const InputFileRead &f) {
        return f.kind != "parameter";
      };
      std::vector<InputFileRead> then, now;
      for (const auto &f :
           parse_input_files (checkpoint.get_text ("scene/input files")))
        if (is_input (f))
          then.push_back (f);
      for (const auto &f : scene.input_files)
        if (is_input (f))
          now.push_back (f);
      for (std::size_t k = 0; k < std::max (then.size (), now.size ()); ++k)
        {
          if (k >= now.size ())
            throw InputError (o.restart + ": the checkpoint's run read the " +
                              then[k].kind + " file '" + then[k].path +
                              "', which this scene does not");
          if (k >= then.size ())
            throw InputError (o.restart + ": the scene reads the " +
                              now[k].kind + " file '" + now[k].path +
                              "', which the checkpoint's run did not");
          if (then[k].hash != now[k].hash || then[k].bytes != now[k].bytes ||
              then[k].kind != now[k].kind)
            throw InputError (
              o.restart + ": the " + now[k].kind + " file '" + now[k].path +
              "' is not what the checkpoint's run read (" +
              std::to_string (now[k].bytes) + " bytes now, " +
              std::to_string (then[k].bytes) +
              " then, or other content): a restart continues the same "
              "scene (restore the file, or start a new run)");
        }
      const double        time = checkpoint.get_scalar ("run/time");
      const unsigned long step = checkpoint.get_count ("run/step");
      const TimeSettings &grid = scene.settings.time;
      if (grid.n_steps < step)
        throw InputError (
          scene.values.section ("Scene").origin ("End time").describe () +
          ": entry 'Scene/End time' = " + short_number (grid.end_time) +
          " s lies before the checkpoint's t = " + short_number (time) +
          " s (step " + std::to_string (step) +
          "); a restart goes on from there");
      // The checkpoint of a run's last step, whose length and end landed
      // on its End time exactly: a longer run's step there ends at
      // step × Time step, which may differ in the last bit.
      const auto   end = saved.find ("Scene/End time");
      const double then_end =
        end != saved.end () ? std::strtod (end->second.c_str (), nullptr) : -1;
      const bool last_step_landed =
        step > 0 && time == then_end &&
        (double (step) * grid.time_step != time ||
         time - double (step - 1) * grid.time_step != grid.time_step);
      if (step < grid.n_steps && last_step_landed)
        notes.push_back (
          o.restart +
          ": the checkpoint is of the last step of a run that "
          "ended at t = " +
          short_number (time) + " s exactly; going on to " +
          short_number (grid.end_time) +
          " s, the results differ by round-off from one run to that end "
          "(doc/restart.md)");
      if (o.max_steps > 0 && o.max_steps < step)
        throw InputError ("--max-steps " + std::to_string (o.max_steps) +
                          " lies before the checkpoint's step " +
                          std::to_string (step) +
                          " (the count is from the run's start)");
    }

    // The line that says how a run ended, and its exit status.
    int
    report_end (const Options   &o,
                const Scene     &scene,
                const Simulator &simulator,
                const RunStatus &status,
                const double     wall_seconds,
                std::ostream    &out,
                std::ostream    &err)
    {
      const SceneSettings &settings = scene.settings;
      if (status.kind == RunStatus::interrupted)
        {
          if (is_output_rank ())
            err << "cello: scene '" << settings.name << "' interrupted by "
                << signal_name (status.signal) << " at t = " << status.time
                << " s (step " << status.steps << " of "
                << settings.time.n_steps << "); output in "
                << printable (simulator.output_directory (), false) << "/\n";
          return exit_interrupted;
        }
      const bool limited =
        o.max_steps > 0 && o.max_steps < settings.time.n_steps;
      if (!o.quiet && is_output_rank ())
        out << "cello: scene '" << settings.name << "' "
            << (limited ? "stopped at --max-steps " +
                            std::to_string (o.max_steps) + ": "
                        : std::string ("done: "))
            << (limited ? o.max_steps * settings.time.time_step
                        : settings.time.end_time)
            << " s simulated in " << std::fixed << std::setprecision (2)
            << wall_seconds << " s; output in "
            << printable (simulator.output_directory (), false) << "/\n";
      return exit_success;
    }

    int
    run (const Options &o, std::ostream &out, std::ostream &err)
    {
#ifdef _OPENMP
      omp_set_num_threads (o.threads);
#endif
      if (o.help)
        {
          out << usage_text << help_text;
          return exit_success;
        }
      if (o.version)
        {
          out << "cello " << version_string () << "\n";
          return exit_success;
        }
      if (o.print)
        {
          const auto format = parse_parameter_format (o.print_format);
          print_parameters (Scene::full_schema (), nullptr, format, out);
          return exit_success;
        }
      if (!o.restart.empty () && !o.prm_file.empty ())
        throw InputError ("--restart takes no scene file ('" + o.prm_file +
                          "'): the checkpoint names its own");
      if (o.prm_file.empty () && o.restart.empty ())
        throw InputError (std::string ("no scene given\n") + usage_text);

      // From here on a SIGINT, SIGTERM or SIGHUP asks the run to stop at
      // a step boundary: one that comes while the scene loads is kept for
      // its first step, and one after its end no longer kills the process.
      const InterruptionHandlers handlers;
      if (o.fit)
        return run_fit (o, out, err);

      std::vector<std::string> notes;
      RunInputs                in = run_inputs (o);
      // One of several ranks: MPI from the start, for the cells (which may
      // be distributed) as for the field.
      if (launched_on_several_ranks ())
        start_mpi ();
      // A run (not a check, not a restart, which restores every cell on
      // every rank) builds only its block of cells where they will be
      // distributed.
      Scene scene =
        Scene::load (in.prm_file,
                     in.overrides,
                     notes,
                     o.restart.empty () && !o.check && !o.print_directory);
      if (!o.restart.empty ())
        {
          // Every entry of the checkpoint's run, "Section/Entry" → value.
          std::map<std::string, std::string> saved;
          flatten_parameters (nlohmann::json::parse (
                                in.checkpoint.get_text ("scene/parameters")),
                              "",
                              saved);
          check_restart_parameters (o.restart, saved, scene);
          check_restart_identity (o, in.checkpoint, saved, scene, notes);
        }
      // Under mpirun every rank reads the same scene: one prints.
      for (const auto &note : notes)
        if (is_lead_process ())
          err << "cello: note: " << printable (note, false) << "\n";
      if (o.print_directory)
        {
          out << printable (o.output.empty () ? scene.settings.output.directory
                                              : o.output,
                            false)
              << "\n";
          return exit_success;
        }
      if (o.restart.empty ())
        check_output_of (scene, o.output, true, o.share_folder);
      else
        check_output_directory (in.restart_directory, "--restart");
      if (o.check)
        {
          if (!o.quiet)
            out << "cello: "
                << printable (o.restart.empty () ? o.prm_file
                                                 : "--restart " + o.restart,
                              false)
                << ": scene '" << scene.settings.name << "' is valid ("
                << scene.population.n_cells () << " cells, "
                << scene.population.n_nodes () << " nodes, "
                << scene.settings.time.n_steps << " steps; "
                << estimate_line (scene) << ")\n";
          return exit_success;
        }

      RunOptions run_options;
      run_options.output_directory =
        o.restart.empty () ? o.output : in.restart_directory;
      run_options.share_folder = o.share_folder;
      run_options.restart      = o.restart.empty () ? nullptr : &in.checkpoint;
      run_options.max_steps    = o.max_steps;
      run_options.show_progress =
        !o.quiet && isatty (STDOUT_FILENO) && is_output_rank ();
      if (!o.quiet && is_lead_process ())
        out << "cello: scene '" << scene.settings.name
            << "': " << estimate_line (scene) << "\n";
      Simulator       simulator (scene, run_options);
      const auto      start  = Timings::Clock::now ();
      const RunStatus status = simulator.run ();
      return report_end (o,
                         scene,
                         simulator,
                         status,
                         seconds_since (start),
                         out,
                         err);
    }
  } // namespace


  int
  run_command_line (const int          argc,
                    const char *const *argv,
                    std::ostream      &out,
                    std::ostream      &err)
  {
    try
      {
        return run (parse (argc, argv), out, err);
      }
    // Under mpirun every rank meets the same error: one prints it.
    catch (const InputError &e)
      {
        if (is_lead_process ())
          err << "cello: error: " << printable_message (e.what ()) << "\n";
        return exit_bad_input;
      }
    catch (const RunError &e)
      {
        if (is_lead_process ())
          err << "cello: run stopped: " << printable_message (e.what ())
              << "\n";
        return exit_run_failed;
      }
    catch (const std::exception &e)
      {
        err << "cello: internal error: " << printable_message (e.what ())
            << "\n";
        return exit_internal_error;
      }
  }
} // namespace cello
