#include <cello/app/command_line.h>
#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>
#include <cello/base/spelling.h>
#include <cello/base/version.h>
#include <cello/field/interface.h>
#include <cello/output/atomic_file.h>
#include <cello/output/checkpoint_file.h>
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
      return line.str ();
    }

    // Where the output goes, and who said so, for the messages.
    void
    check_output_of (const Scene &scene, const std::string &output)
    {
      if (!output.empty ())
        check_output_directory (output, "--output");
      else
        {
          const ParameterValues o     = scene.values.section ("Output");
          const std::string     entry = o.get ("Directory").empty ()
                                          ? "Scene/Name (the output directory " +
                                          scene.settings.output.directory + ")"
                                          : o.origin ("Directory").describe () +
                                          ": entry 'Output/Directory'";
          check_output_directory (scene.settings.output.directory, entry);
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
    check_restart_parameters (const std::string  &file,
                              const StateArchive &checkpoint,
                              const Scene        &scene)
    {
      std::ostringstream now;
      print_parameters (scene.schema,
                        &scene.values,
                        ParameterFormat::json,
                        now);
      std::map<std::string, std::string> saved, current;
      flatten_parameters (nlohmann::json::parse (
                            checkpoint.get_text ("scene/parameters")),
                          "",
                          saved);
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
      "[--output DIR] [--quiet] [--threads N]\n"
      "       cello --restart CHECKPOINT.h5 [--set ...]... [--output DIR]\n"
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
      "  --output DIR         write the output into DIR instead\n"
      "  --quiet              no progress line and no closing report\n"
      "  --threads N          threads for the per-cell mechanics (default 1);\n"
      "                       results are bit-identical for any N\n"
      "  --max-steps N        stop after N steps, status 'step limit' in\n"
      "                       summary.json (a testing aid)\n"
      "  --restart FILE       continue the run a checkpoint (Output/Checkpoint\n"
      "                       interval) saved, into its output directory, bit\n"
      "                       for bit; --set may change Scene/End time and\n"
      "                       Output entries only\n"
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
           print = false;
    };

    Options
    parse (const int argc, const char *const *argv)
    {
      const std::vector<std::string> known = {"--set",
                                              "--output",
                                              "--quiet",
                                              "--threads",
                                              "--max-steps",
                                              "--restart",
                                              "--check",
                                              "--print-parameters",
                                              "--print-output-directory",
                                              "--help",
                                              "--version"};
      Options                        o;
      for (int i = 1; i < argc; ++i)
        {
          const std::string arg      = argv[i];
          const auto        value_of = [&] (const std::string &option) {
            if (arg.size () > option.size () && arg[option.size ()] == '=')
              return arg.substr (option.size () + 1);
            if (i + 1 >= argc)
              throw InputError (option + " needs a value");
            return std::string (argv[++i]);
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
              char             *end  = nullptr;
              const long        n    = std::strtol (text.c_str (), &end, 10);
              if (text.empty () || *end != '\0' || n < 1 || n > 1024)
                throw InputError ("--threads " + text +
                                  ": expected a whole number from 1 to 1024");
              o.threads = int (n);
            }
          else if (is ("--max-steps"))
            {
              const std::string text = value_of ("--max-steps");
              char             *end  = nullptr;
              const long long   n    = std::strtoll (text.c_str (), &end, 10);
              if (text.empty () || *end != '\0' || n < 1)
                throw InputError ("--max-steps " + text +
                                  ": expected a whole number of at least 1");
              o.max_steps = static_cast<unsigned long> (n);
            }
          else if (is ("--restart"))
            o.restart = value_of ("--restart");
          else if (arg == "--check")
            o.check = true;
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
            throw InputError ("unknown option '" + arg + "'" +
                              did_you_mean (arg, known) + "\n" + usage_text);
          else if (o.prm_file.empty ())
            o.prm_file = arg;
          else
            throw InputError ("more than one parameter file ('" + o.prm_file +
                              "' and '" + arg + "')\n" + usage_text);
        }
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
        err << "cello: note: " << note << "\n";
      const std::string directory =
        o.output.empty () ? scene.settings.output.directory + "-fit" : o.output;
      check_output_directory (directory,
                              o.output.empty () ? "the fit's output directory"
                                                : "--output");
      std::ostringstream log;
      const FitResult    r = fit_scene_parameter (o.prm_file,
                                               o.overrides,
                                               o.data_file,
                                               o.quiet ? log : out);

      std::filesystem::create_directories (directory);
      std::ostringstream csv;
      csv.precision (12);
      csv << "load,measured,simulated\n";
      for (std::size_t i = 0; i < r.loads.size (); ++i)
        csv << r.loads[i] << "," << r.measured[i] << "," << r.simulated[i]
            << "\n";
      write_file_atomically (directory + "/fit.csv", csv.str ());
      nlohmann::ordered_json j;
      j["scene"]            = scene.settings.name;
      j["data"]             = o.data_file;
      j["parameter"]        = r.parameter;
      j["fitted value"]     = r.value;
      j["standard error"]   = r.standard_error;
      j["rms residual"]     = r.rms_residual;
      j["observable"]       = scene.values.get ("Fit/Observable");
      j["simulated curves"] = r.evaluations;
      write_file_atomically (directory + "/fit.json", j.dump (2) + "\n");
      if (!o.quiet)
        out << "cello fit: " << r.parameter << " = " << r.value << " ± "
            << r.standard_error << " (rms residual " << r.rms_residual
            << " after " << r.evaluations << " curves); " << directory
            << "/fit.json\n";
      return exit_success;
    }

    // What a run starts from: the scene file and the --set list, and for
    // a restart the checkpoint, whose scene, --set list (then the new
    // one, which may change what can change mid-run only) and output
    // directory these are.
    struct RunInputs
    {
      std::string              prm_file;
      std::vector<std::string> overrides;
      StateArchive             checkpoint;
      std::string              restart_directory;
    };

    RunInputs
    run_inputs (const Options &o)
    {
      RunInputs in{o.prm_file, o.overrides, {}, {}};
      if (o.restart.empty ())
        return in;
      CheckpointHeader header;
      in.checkpoint = read_checkpoint_file (o.restart, header);
      if (header.version != version_string ())
        throw InputError (o.restart + ": written by cello " + header.version +
                          "; this is cello " + version_string () +
                          " (continue it with the version that wrote it)");
      in.prm_file = in.checkpoint.get_text ("scene/parameter file");
      in.overrides.clear ();
      std::istringstream saved (in.checkpoint.get_text ("scene/overrides"));
      for (std::string line; std::getline (saved, line);)
        if (!line.empty ())
          in.overrides.push_back (line);
      in.overrides.insert (in.overrides.end (),
                           o.overrides.begin (),
                           o.overrides.end ());
      in.restart_directory = in.checkpoint.get_text ("scene/output directory");
      return in;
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
                << simulator.output_directory () << "/\n";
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
            << wall_seconds << " s; output in " << simulator.output_directory ()
            << "/\n";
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
        check_restart_parameters (o.restart, in.checkpoint, scene);
      // Under mpirun every rank reads the same scene: one prints.
      for (const auto &note : notes)
        if (is_lead_process ())
          err << "cello: note: " << note << "\n";
      if (o.print_directory)
        {
          out << (o.output.empty () ? scene.settings.output.directory
                                    : o.output)
              << "\n";
          return exit_success;
        }
      check_output_of (scene, o.output);
      if (o.check)
        {
          if (!o.quiet)
            out << "cello: " << o.prm_file << ": scene '" << scene.settings.name
                << "' is valid (" << scene.population.n_cells () << " cells, "
                << scene.population.n_nodes () << " nodes, "
                << scene.settings.time.n_steps << " steps; "
                << estimate_line (scene) << ")\n";
          return exit_success;
        }

      RunOptions run_options;
      run_options.output_directory =
        o.output.empty () ? in.restart_directory : o.output;
      run_options.restart   = o.restart.empty () ? nullptr : &in.checkpoint;
      run_options.max_steps = o.max_steps;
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
          err << "cello: error: " << e.what () << "\n";
        return exit_bad_input;
      }
    catch (const RunError &e)
      {
        if (is_lead_process ())
          err << "cello: run stopped: " << e.what () << "\n";
        return exit_run_failed;
      }
    catch (const std::exception &e)
      {
        err << "cello: internal error: " << e.what () << "\n";
        return exit_internal_error;
      }
  }
} // namespace cello
