#include <cello/analysis/sorting_observer.h>
#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>
#include <cello/base/prm_reader.h>
#include <cello/geometry/mesh_io.h>
#include <cello/scenes/cell_distribution.h>
#include <cello/scenes/fit.h>
#include <cello/scenes/population_builder.h>
#include <cello/scenes/resource_estimate.h>
#include <cello/scenes/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

namespace cello
{
  namespace
  {
    template <typename Interface>
    std::vector<std::string>
    plugin_names ()
    {
      return PluginRegistry<Interface>::instance ().names ();
    }

    void
    declare_core (SectionSpec &schema)
    {
      SectionSpec &scene = schema.enter ("Scene");
      scene.declare ("Name",
                     "",
                     Pattern::text (),
                     "",
                     "Name of the scene; the default output directory is "
                     "output/<Name>. Empty: the parameter file's name "
                     "without .prm.");
      scene.declare ("Description",
                     "",
                     Pattern::text (),
                     "",
                     "One line on what the scene shows (copied to "
                     "summary.json).");
      scene.declare ("End time",
                     "1",
                     Pattern::real (0),
                     "s",
                     "Simulated time at which the run stops.");
      scene.declare ("Time step",
                     "1e-3",
                     Pattern::real (0),
                     "s",
                     "Time step of the cell mechanics (and the grid of the "
                     "output and coupling times); must be positive. See Time "
                     "step control for steps above the explicit stability "
                     "limit of the effects.");
      scene.declare (
        "Time step control",
        "refuse",
        Pattern::selection ({"refuse", "substep", "adaptive", "unchecked"}),
        "",
        "What cello does with the explicit stability limit of the named "
        "effects (a Gershgorin bound of their stiffness over the node mass, "
        "or over the drag for the overdamped integrator): refuse a Time step "
        "above it, naming the allowed value; substep, splitting every step "
        "into the fewest equal sub-steps below Stability fraction × limit; "
        "or adaptive, choosing that number again at every step from the "
        "current limit and from Maximum node displacement; unchecked runs "
        "the given step whatever the limit, only to see what the limit "
        "prevents (the stability suite's broken variants).");
      scene.declare ("Stability fraction",
                     "0.9",
                     Pattern::real (1e-3, 1),
                     "",
                     "Sub-steps are at most this fraction of the stability "
                     "limit.");
      scene.declare ("Maximum node displacement",
                     "0",
                     Pattern::real (0),
                     "µm",
                     "adaptive only: sub-steps are also short enough that "
                     "the fastest node of the last sub-step moves at most "
                     "this far in one; 0: no such bound.");
      scene.declare ("Step guards",
                     "true",
                     Pattern::boolean (),
                     "",
                     "Every step, check that positions, velocities, forces "
                     "and field values are finite, that no facet has "
                     "collapsed below 1e-6 of its rest area and no cell has "
                     "turned inside out; stop the run in that step, naming "
                     "cell and node, with the last good state in "
                     "failure/. Turn off only to see what they prevent.");
      scene.declare ("Output interval",
                     "0.1",
                     Pattern::real (0),
                     "s",
                     "Simulated time between two outputs (VTK files and "
                     "statistics rows); 0 writes only the first and last "
                     "state.");
      scene.declare ("Memory limit",
                     "0",
                     Pattern::real (0),
                     "GB",
                     "A scene whose estimated peak memory exceeds this is "
                     "refused before anything is allocated (the estimate is "
                     "printed by --check and recorded in summary.json); 0: "
                     "the memory available when cello starts (MemAvailable).");
      scene.declare ("Random seed",
                     "1",
                     Pattern::integer (0),
                     "",
                     "Seed of every random stream of the run: the same seed "
                     "gives the same run.");
      scene.declare ("Effects",
                     "",
                     Pattern::multiple_selection (plugin_names<Effect> ()),
                     "",
                     "The physics of the scene, a comma-separated list of "
                     "effect names. Only these are built and run, and only "
                     "their sections are read.");
      scene.declare ("Integrator",
                     "semi-implicit Euler",
                     Pattern::selection (plugin_names<Integrator> ()),
                     "",
                     "Time integrator of the node equations.");

      SectionSpec &medium = schema.enter ("Medium");
      medium.declare ("Drag coefficient",
                      "0.01",
                      Pattern::real (0),
                      "pN·s/µm",
                      "Viscous drag γ of the medium on each node: the force "
                      "−γ v. 0 means no medium.");

      SectionSpec &constraints = schema.enter ("Constraints");
      constraints.declare ("Tolerance",
                           "1e-12",
                           Pattern::real (0),
                           "",
                           "Relative residual at which coupled constraints "
                           "(volume, substrate, fixed nodes) count as met.");
      constraints.declare ("Maximum iterations",
                           "50",
                           Pattern::integer (1, 100000),
                           "",
                           "Iterations over the constraints allowed per step "
                           "before the run stops with an error.");

      SectionSpec &coupling = schema.enter ("Coupling");
      coupling.declare ("Type",
                        "one-way",
                        Pattern::selection ({"one-way", "two-way"}),
                        "",
                        "one-way: the clump is the only source; two-way: "
                        "every other cell also secretes through its footprint "
                        "(needs Field/Type = diffusion).");
      coupling.declare ("Secretion rate",
                        "0.01",
                        Pattern::real (0),
                        "amount/s",
                        "What each cell releases with two-way coupling, shared "
                        "equally by its footprint nodes.");
      coupling.declare ("Footprint height",
                        "0.5",
                        Pattern::real (0),
                        "µm",
                        "A cell's footprint: its nodes with z at most this; a "
                        "cell without such nodes secretes nothing.");
      coupling.declare ("Splitting",
                        "Lie",
                        Pattern::selection ({"Lie", "Strang"}),
                        "",
                        "Lie: the field step, then the cell steps; Strang: "
                        "half the cell steps, the field step, the other half "
                        "(Cell steps per field step must then be even).");
      coupling.declare ("Cell steps per field step",
                        "1",
                        Pattern::integer (1, 1000000),
                        "",
                        "n_sub: the field advances by dt_field = n_sub × "
                        "Scene/Time step; Scene/End time must then be a "
                        "multiple of dt_field.");
      coupling.declare ("Field evaluation",
                        "per field step",
                        Pattern::selection (
                          {"per field step", "per cell step"}),
                        "",
                        "When the field is sampled at the node positions for "
                        "chemotaxis: after each field step (the nodes' "
                        "positions then), or before every cell step.");

      SectionSpec &field = schema.enter ("Field");
      field.declare ("Type",
                     "none",
                     Pattern::selection (plugin_names<Field> ()),
                     "",
                     "The chemoattractant field: only the chosen field is "
                     "built and its section read.");
      field.declare ("Clump centre",
                     "0, 0, 0",
                     Pattern::real_list (3, 3),
                     "µm",
                     "Centre of the clump, the chemoattractant source (the "
                     "field lives in the substrate plane; z is ignored).");
      field.declare ("Source radius",
                     "10",
                     Pattern::real (0),
                     "µm",
                     "Radius a of the disc over which the clump releases the "
                     "chemoattractant.");
      field.declare ("Source rate",
                     "1",
                     Pattern::real (0),
                     "amount/s",
                     "Total release rate Q of the clump.");
      field.declare ("Diffusion coefficient",
                     "1000",
                     Pattern::real (0),
                     "µm²/s",
                     "D of the chemoattractant on the substrate.");
      field.declare ("Decay rate",
                     "0.1",
                     Pattern::real (0),
                     "1/s",
                     "Decay λ of the chemoattractant; ℓ = √(D/λ) is the "
                     "decay length of the steady field.");

      SectionSpec &output = schema.enter ("Output");
      output.declare ("Directory",
                      "",
                      Pattern::text (),
                      "",
                      "Where the run writes its files; empty means "
                      "output/<Scene/Name>. The --output option overrides "
                      "it.");
      output.declare ("Postprocess",
                      "",
                      Pattern::text (),
                      "",
                      "Comma-separated scripts of postprocess/ that "
                      "scripts/run calls with the output directory after a "
                      "successful run (figures); listed in summary.json.");
      output.declare ("VTK",
                      "true",
                      Pattern::boolean (),
                      "",
                      "Write cell surfaces (and the field) as VTK for "
                      "ParaView at every output time.");
      output.declare ("Format",
                      "vtk",
                      Pattern::selection ({"vtk", "hdf5", "both"}),
                      "",
                      "Where the cells' frames go when Output/VTK is true: "
                      "'vtk', a .vtp per frame listed in cells.pvd; "
                      "'hdf5', one cells.h5 for all frames (topology "
                      "written once) indexed by cells.xdmf, for large "
                      "populations; 'both'. The field is written as VTK.");
      output.declare ("Checkpoint interval",
                      "0",
                      Pattern::real (0),
                      "s",
                      "Simulated time between checkpoints "
                      "(checkpoints/checkpoint_STEP.h5, HDF5: everything "
                      "the run needs to go on; cello --restart FILE "
                      "continues it bit for bit); a whole multiple of "
                      "Scene/Time step. 0: none by simulated time.");
      output.declare ("Checkpoint wall interval",
                      "0",
                      Pattern::real (0),
                      "min",
                      "Minutes of wall time between checkpoints (at the "
                      "first step boundary after each); 0: none by wall "
                      "time. A SIGINT or SIGTERM also writes one when "
                      "either interval is set.");
      output.declare ("Checkpoints kept",
                      "2",
                      Pattern::integer (1, 1000000),
                      "",
                      "How many of the newest checkpoints stay; older ones "
                      "are removed as new ones are written.");
      output.declare ("VTK encoding",
                      "compressed",
                      Pattern::selection ({"compressed", "binary", "ascii"}),
                      "",
                      "How the cells' .vtp files store their arrays: "
                      "'compressed', zlib blocks in the appended section "
                      "(about a fifth of the raw size); 'binary', raw in "
                      "the appended section (the fastest to write); or "
                      "'ascii', as text (10 significant digits). ParaView "
                      "and postprocess/vtk_surface.py read all three.");
      output.declare ("Field samples",
                      "0",
                      Pattern::integer (0, 4096),
                      "",
                      "n > 0: at the end of a completed run, write "
                      "field_samples.csv, the field c at n × 4n points of "
                      "the annulus Field sample annulus around Field/Clump "
                      "centre (midpoints in r and θ) with their area "
                      "weights r Δr Δθ, so that two runs' fields can be "
                      "compared in L2 whatever their meshes (the accuracy "
                      "studies do). 0: none.");
      output.declare ("Field sample annulus",
                      "50, 400",
                      Pattern::real_list (2, 2, 0),
                      "µm",
                      "Inner and outer radius of the sampled annulus.");

      SectionSpec &parallel = schema.enter ("Parallel");
      parallel.declare (
        "Cell ownership",
        "balanced",
        Pattern::selection ({"balanced", "field partition"}),
        "",
        "Which MPI rank owns each cell when the cells are distributed over "
        "ranks (mpirun -np P, P > 1): balanced, a recursive coordinate "
        "bisection of the cells' centroids into parts of equal cell count; "
        "field partition, the rank that owns the diffusion field's mesh "
        "cell under the centroid (its p4est partition), so that a cell's "
        "field samples are mostly taken on its own rank, with parts as "
        "uneven as the cells are over the mesh. Without a field split over "
        "the ranks, balanced. The results are the same either way.");

      declare_sorting_parameters (schema.enter ("Sorting"));
      declare_population_parameters (schema.enter ("Cells"));
      declare_fit_parameters (schema.enter ("Fit"));
    }

    template <typename Interface>
    void
    declare_plugin (SectionSpec &schema, const std::string &name)
    {
      const auto &plugin =
        PluginRegistry<Interface>::instance ().get (name, "");
      if (!plugin.section.empty ())
        plugin.declare_parameters (schema.enter_path (plugin.section));
    }

    template <typename Interface>
    void
    declare_all_plugins (SectionSpec &schema)
    {
      for (const auto &[name, plugin] :
           PluginRegistry<Interface>::instance ().all ())
        if (!plugin.section.empty ())
          plugin.declare_parameters (schema.enter_path (plugin.section));
    }

    // The reference page's word on each plugin of a family: a list in the
    // section of the entry that chooses them (@p choice), and a line in
    // each plugin's own section saying when it is read.
    template <typename Interface>
    void
    describe_plugins (SectionSpec       &schema,
                      const std::string &chooser,
                      const std::string &choice)
    {
      std::string list = "The " + std::string (Interface::plugin_family) +
                         "s that " + choice + " chooses from:";
      for (const auto &[name, plugin] :
           PluginRegistry<Interface>::instance ().all ())
        {
          list +=
            "\n- `" + name + "`" +
            (plugin.section.empty () ? std::string ()
                                     : " (section " + plugin.section + ")") +
            ": " + plugin.description + ".";
          if (!plugin.section.empty ())
            schema.enter_path (plugin.section)
              .describe ("Read when " + choice + " names `" + name +
                         "`: " + plugin.description + ".");
        }
      schema.enter_path (chooser).describe (list);
    }

    // Why a section of a registered but unnamed plugin may be skipped.
    std::string
    unused_plugin_section (const std::string &path)
    {
      for (const auto &[name, plugin] : EffectRegistry::instance ().all ())
        if (plugin.section == path)
          return "effect '" + name + "' is not in Scene/Effects";
      for (const auto &[name, plugin] : FieldRegistry::instance ().all ())
        if (plugin.section == path)
          return "Field/Type is not '" + name + "'";
      for (const auto &[name, plugin] : IntegratorRegistry::instance ().all ())
        if (plugin.section == path)
          return "Scene/Integrator is not '" + name + "'";
      return "";
    }

    // The value a selection entry takes, checked against the registry
    // before the schema that depends on it is built.
    template <typename Interface>
    std::vector<std::string>
    chosen_plugins (const std::vector<Assignment> &assignments,
                    const std::string             &path,
                    const std::string             &fallback,
                    const bool                     several)
    {
      ValueOrigin       origin;
      const std::string value =
        last_value (assignments, path, fallback, &origin);
      const std::string where =
        (origin.file.empty () ? std::string ("default") : origin.describe ()) +
        ": entry '" + path + "': ";
      std::vector<std::string> names;
      std::stringstream        items (value);
      std::string              item;
      while (std::getline (items, item, several ? ',' : '\n'))
        {
          item.erase (0, item.find_first_not_of (" \t"));
          item.erase (item.find_last_not_of (" \t") + 1);
          if (item.empty () && several)
            continue;
          PluginRegistry<Interface>::instance ().get (item, where);
          if (std::find (names.begin (), names.end (), item) != names.end ())
            throw InputError (where + "'" + item + "' is named twice");
          names.push_back (item);
        }
      if (!several && names.empty ())
        PluginRegistry<Interface>::instance ().get ("", where);
      return names;
    }

    // An entry set twice in one file is a mistake (the last would win
    // silently). A file that includes another may set an entry again
    // after the include: that is how a scene overrides its base
    // (prms/aggregation-*.prm on prms/include/aggregation.prm); and --set
    // overrides any file, a later --set an earlier one (how the study
    // scripts layer their settings).
    void
    refuse_duplicates (const std::vector<Assignment> &assignments)
    {
      std::map<std::pair<std::string, std::string>, unsigned int> first;
      for (const Assignment &a : assignments)
        {
          if (a.origin.line == 0)
            continue; // a --set
          const auto [it, fresh] =
            first.emplace (std::make_pair (a.origin.file, a.path ()),
                           a.origin.line);
          if (!fresh)
            throw InputError (a.origin.describe () + ": entry '" + a.path () +
                              "' is set again (first at line " +
                              std::to_string (it->second) +
                              "); set each entry once");
        }
    }

    std::string
    short_number (const double x)
    {
      std::ostringstream text;
      text.precision (6);
      text << x;
      return text.str ();
    }

    // The time loop counts steps in integers: End time / Time step steps
    // (a short last one lands on End time) and an output every
    // Output interval / Time step of them. Both are checked here, so that
    // no run is cut short by an overflow and no output time falls between
    // steps (or repeats forever once the interval is below the rounding of
    // the time).
    void
    count_steps (const ParameterValues    &scene,
                 SceneSettings            &s,
                 std::vector<std::string> &notes)
    {
      const double steps = s.end_time / s.time_step;
      if (!(steps <= double (SceneSettings::maximum_steps)))
        scene.fail ("End time",
                    "needs " + short_number (steps) +
                      " steps of Scene/Time step = " +
                      short_number (s.time_step) + " s; at most " +
                      short_number (double (SceneSettings::maximum_steps)) +
                      " (2^53, the exact range of the step counter) are "
                      "allowed: with this Time step, End time <= " +
                      short_number (double (SceneSettings::maximum_steps) *
                                    s.time_step) +
                      " s");
      s.n_steps      = s.end_time > 0
                         ? static_cast<unsigned long> (std::ceil (steps - 1e-9))
                         : 0;
      s.output_every = 0;
      // The default interval is no one's choice: put it on the step grid
      // (with a note) instead of refusing an entry the scene never set.
      if (s.output_interval > 0 &&
          scene.origin ("Output interval").file.empty ())
        {
          const double every =
            std::max (1.0, std::round (s.output_interval / s.time_step));
          if (std::abs (every * s.time_step - s.output_interval) >
              1e-9 * s.output_interval)
            notes.push_back ("Scene/Output interval (the default " +
                             short_number (s.output_interval) +
                             " s) is not a whole number of Scene/Time step = " +
                             short_number (s.time_step) +
                             " s: an output every " + short_number (every) +
                             " steps (" + short_number (every * s.time_step) +
                             " s)");
          s.output_every = static_cast<unsigned long> (every);
          return;
        }
      if (s.output_interval > 0)
        {
          const double every = s.output_interval / s.time_step;
          const double whole = std::round (every);
          if (every < 1 - 1e-9)
            scene.fail ("Output interval",
                        "is shorter than Scene/Time step = " +
                          short_number (s.time_step) +
                          " s; outputs come at the end of steps: give a "
                          "whole multiple of the time step, or 0 for the "
                          "first and last state only");
          if (std::abs (every - whole) > 1e-9 * every)
            scene.fail ("Output interval",
                        "is not a whole multiple of Scene/Time step = " +
                          short_number (s.time_step) +
                          " s (outputs come at the end of steps); the "
                          "nearest are " +
                          short_number (std::floor (every) * s.time_step) +
                          " and " +
                          short_number (std::ceil (every) * s.time_step) +
                          " s");
          s.output_every = static_cast<unsigned long> (whole);
        }
    }

    SceneSettings
    read_settings (const ParameterValues    &values,
                   const std::string        &prm_file,
                   std::vector<std::string> &notes)
    {
      SceneSettings s;
      const auto    scene = values.section ("Scene");
      s.name              = scene.get ("Name");
      if (s.name.empty ())
        {
          // A scene without a Name writes where its file says, not into
          // the output of another scene.
          s.name = std::filesystem::path (prm_file).stem ().string ();
          if (s.name.empty ())
            s.name = "scene";
        }
      s.description        = scene.get ("Description");
      s.end_time           = scene.get_double ("End time");
      s.time_step          = scene.get_double ("Time step");
      s.time_step_control  = scene.get ("Time step control") == "substep"
                               ? TimeStepControl::substep
                             : scene.get ("Time step control") == "adaptive"
                               ? TimeStepControl::adaptive
                             : scene.get ("Time step control") == "unchecked"
                               ? TimeStepControl::unchecked
                               : TimeStepControl::refuse;
      s.stability_fraction = scene.get_double ("Stability fraction");
      s.maximum_node_displacement =
        scene.get_double ("Maximum node displacement");
      s.step_guards     = scene.get_bool ("Step guards");
      s.output_interval = scene.get_double ("Output interval");
      s.random_seed =
        static_cast<unsigned long> (scene.get_integer ("Random seed"));
      s.effect_names     = scene.get_list ("Effects");
      s.integrator_name  = scene.get ("Integrator");
      s.field_name       = values.get ("Field/Type");
      s.drag             = values.get_double ("Medium/Drag coefficient");
      s.strang           = values.get ("Coupling/Splitting") == "Strang";
      s.two_way          = values.get ("Coupling/Type") == "two-way";
      s.secretion_rate   = values.get_double ("Coupling/Secretion rate");
      s.footprint_height = values.get_double ("Coupling/Footprint height");
      s.cell_steps_per_field_step = static_cast<unsigned int> (
        values.get_integer ("Coupling/Cell steps per field step"));
      s.sample_every_cell_step =
        values.get ("Coupling/Field evaluation") == "per cell step";
      if (s.cell_steps_per_field_step > 1 || s.strang)
        {
          const double field_step = s.cell_steps_per_field_step * s.time_step;
          const double steps      = s.end_time / field_step;
          if (std::abs (steps - std::round (steps)) > 1e-9 * steps)
            values.fail ("Scene/End time",
                         "is not a whole number of field steps (dt_field = " +
                           std::to_string (field_step) +
                           " s = Coupling/Cell steps per field step × "
                           "Scene/Time step)");
        }
      if (s.strang && s.cell_steps_per_field_step % 2 != 0)
        values.fail ("Coupling/Cell steps per field step",
                     "must be even with Splitting = Strang (half the cell "
                     "steps on each side of the field step)");
      s.cells_follow_field =
        values.get ("Parallel/Cell ownership") == "field partition";
      s.constraint_tolerance  = values.get_double ("Constraints/Tolerance");
      s.constraint_iterations = static_cast<unsigned int> (
        values.get_integer ("Constraints/Maximum iterations"));
      s.output_directory = values.get ("Output/Directory");
      s.write_vtk        = values.get_bool ("Output/VTK");
      s.checkpoint_wall_minutes =
        values.get_double ("Output/Checkpoint wall interval");
      s.checkpoints_kept = static_cast<unsigned int> (
        values.get_integer ("Output/Checkpoints kept"));
      {
        const double interval =
          values.get_double ("Output/Checkpoint interval");
        const double every = interval / s.time_step;
        if (interval > 0 && s.time_step > 0 &&
            (every < 1 - 1e-9 ||
             std::abs (every - std::round (every)) > 1e-9 * every))
          values.fail (
            "Output/Checkpoint interval",
            "is not a whole multiple of Scene/Time step = " +
              short_number (s.time_step) +
              " s (checkpoints come at the end of steps); the "
              "nearest are " +
              short_number (std::max (1.0, std::floor (every)) * s.time_step) +
              " and " +
              short_number (std::max (1.0, std::ceil (every)) * s.time_step) +
              " s");
        s.checkpoint_every = interval > 0 && s.time_step > 0
                               ? static_cast<unsigned long> (std::round (every))
                               : 0;
      }
      const std::string format   = values.get ("Output/Format");
      s.cells_vtk                = format != "hdf5";
      s.cells_hdf5               = format != "vtk";
      const std::string encoding = values.get ("Output/VTK encoding");
      s.vtk_encoding             = encoding == "ascii"    ? VtkEncoding::ascii
                                   : encoding == "binary" ? VtkEncoding::binary
                                                          : VtkEncoding::compressed;
      s.field_samples =
        static_cast<unsigned int> (values.get_integer ("Output/Field samples"));
      s.field_sample_annulus = values.get_reals ("Output/Field sample annulus");
      if (!(s.field_sample_annulus[0] < s.field_sample_annulus[1]))
        values.fail ("Output/Field sample annulus",
                     "give inner < outer radius");
      s.postprocess = values.get_list ("Output/Postprocess");
      for (const auto &script : s.postprocess)
        if (script.empty () || script.find ('/') != std::string::npos ||
            script.size () < 4 || script.substr (script.size () - 3) != ".py")
          values.fail ("Output/Postprocess",
                       "'" + script +
                         "' is not the name of a script in postprocess/ "
                         "(like 'plot_statistics.py')");

      if (s.name.empty () || s.name.find ('/') != std::string::npos)
        scene.fail ("Name", "must be a non-empty name without '/'");
      // It names the output directory (output/<Name>), and a file name
      // holds at most 255 bytes.
      if (s.name.size () > 200)
        scene.fail ("Name",
                    "is " + std::to_string (s.name.size ()) +
                      " characters long; at most 200 (it names the output "
                      "directory)");
      if (!(s.time_step > 0))
        scene.fail ("Time step", "must be positive");
      if (s.time_step > s.end_time && s.end_time > 0)
        scene.fail ("Time step",
                    "is longer than Scene/End time = " +
                      scene.get ("End time") + "; shorten it");
      count_steps (scene, s, notes);
      if (s.output_directory.empty ())
        s.output_directory = "output/" + s.name;
      return s;
    }
  } // namespace


  namespace
  {
    Chemoattractant
    read_chemoattractant (const Scene &scene)
    {
      const auto      field = scene.values.section ("Field");
      Chemoattractant chemo;
      chemo.centre        = to_vec (field.get_point ("Clump centre"));
      chemo.source_radius = field.get_double ("Source radius");
      chemo.source_rate   = field.get_double ("Source rate");
      chemo.diffusion     = field.get_double ("Diffusion coefficient");
      chemo.decay         = field.get_double ("Decay rate");
      if (scene.field->has_chemoattractant ())
        {
          if (!(chemo.source_radius > 0))
            field.fail ("Source radius", "must be positive");
          if (!(chemo.diffusion > 0))
            field.fail ("Diffusion coefficient", "must be positive");
          if (!(chemo.decay > 0))
            field.fail ("Decay rate",
                        "must be positive (without decay a steady field does "
                        "not exist on an unbounded substrate)");
        }
      return chemo;
    }

    // The estimate, and the refusal of a scene that would not fit: the
    // message names the estimate, what it is made of and the entry of the
    // largest part.
    ResourceEstimate
    estimate_resources (const Scene           &scene,
                        const SurfaceMesh     &shape,
                        const Chemoattractant &chemo)
    {
      const SceneSettings &s = scene.settings;
      ResourceEstimate     e;
      e.baseline_bytes = current_rss_bytes ();
      e.cells = double (requested_cells (scene.values.section ("Cells")));
      e.nodes = e.cells * double (shape.vertices.size ());
      e.population_bytes = e.nodes * ResourceEstimate::bytes_per_node;
      // The cell pairs that the broad phase keeps: those whose boxes come
      // within the largest interaction range r plus the pair list's skin
      // (r / 2), so whose centres are within about s + 1.5 r (s: the
      // cell's size). The cells spread over the disc of the outer Scatter
      // radius R and do not overlap, so a cell has at most N (s + 1.5 r)²
      // / R² such neighbours, nor more than fit around it, ((2 (s + 1.5 r)
      // + s) / s)², nor more than N − 1. Contact pushes the nodes of a
      // pair's cells that lie within its δ of the other (about 2 δ / s of
      // a cell's n nodes): 2 n min(1, 2 δ / s) pushes a pair.
      double      range = 0;
      std::string range_entry;
      for (const auto &effect : scene.effects)
        if (effect->interaction_range () > range)
          {
            range       = effect->interaction_range ();
            range_entry = effect->interaction_range_entry ();
          }
      if (range > 0 && e.cells > 1)
        {
          Vec3 low = shape.vertices[0], high = low;
          for (const Vec3 &v : shape.vertices)
            {
              low  = low.cwiseMin (v);
              high = high.cwiseMax (v);
            }
          const double size = (high - low).maxCoeff ();
          const double outer =
            std::max (scene.values.section ("Cells").get_reals (
                        "Scatter radii")[1],
                      size);
          const double reach = size + 1.5 * range;
          const double around =
            ((2 * reach + size) / size) * ((2 * reach + size) / size);
          const double neighbours = std::min (
            {e.cells - 1, e.cells * (reach / outer) * (reach / outer), around});
          e.cell_pairs  = 0.5 * e.cells * neighbours;
          double pushes = 0;
          for (const auto &effect : scene.effects)
            pushes += effect->pushes_per_cell_pair (
              (unsigned int)shape.vertices.size (),
              size);
          e.pairs_bytes =
            e.cell_pairs * (ResourceEstimate::bytes_per_pair +
                            pushes * ResourceEstimate::bytes_per_push);
        }
      e.field_dofs  = scene.field->estimated_dofs (chemo);
      e.field_bytes = e.field_dofs > 0
                        ? e.field_dofs * ResourceEstimate::bytes_per_field_dof +
                            ResourceEstimate::bytes_per_field_solver
                        : 0;
      // n × 4n points of the annulus at the end (Output/Field samples),
      // written whatever the field (Field/Type = none too).
      const double samples = double (s.field_samples);
      e.samples_bytes =
        4 * samples * samples * ResourceEstimate::bytes_per_sample;
      e.node_steps = e.nodes * double (s.n_steps);
      // A quasi-static step is a relaxation of up to Maximum iterations,
      // each a node-step of every node: its bound, not a guess.
      if (scene.integrator->is_quasi_static ())
        {
          e.node_steps *= double (scene.integrator->maximum_iterations ());
          e.node_steps_bound = true;
        }
      const double field_steps =
        e.field_dofs > 0
          ? std::ceil (double (s.n_steps) / s.cell_steps_per_field_step)
          : 0;
      e.field_dof_steps = e.field_dofs * field_steps;

      const double given = scene.values.get_double ("Scene/Memory limit");
      const double limit = given > 0 ? given * 1e9 : available_memory_bytes ();
      if (limit > 0 && e.peak_bytes () > limit)
        {
          const double      largest = std::max ({e.population_bytes,
                                                 e.field_bytes,
                                                 e.samples_bytes,
                                                 e.pairs_bytes});
          const std::string entry =
            largest < e.baseline_bytes      ? "Scene/Memory limit"
            : largest == e.population_bytes ? "Cells/Number of cells"
            : largest == e.field_bytes      ? "Field/Diffusion/Refinement"
            : largest == e.samples_bytes    ? "Output/Field samples"
            : range_entry.empty ()          ? "Cells/Number of cells"
                                            : range_entry;
          std::string parts =
            "the program " + describe_bytes (e.baseline_bytes);
          if (e.nodes > 0)
            parts += ", " + short_number (e.nodes) + " nodes × " +
                     short_number (ResourceEstimate::bytes_per_node) +
                     " B = " + describe_bytes (e.population_bytes);
          if (e.field_dofs > 0)
            parts += ", " + short_number (e.field_dofs) + " field DoFs × " +
                     short_number (ResourceEstimate::bytes_per_field_dof) +
                     " B + " +
                     describe_bytes (ResourceEstimate::bytes_per_field_solver) +
                     " = " + describe_bytes (e.field_bytes);
          if (e.pairs_bytes > 0)
            parts += ", about " + short_number (e.cell_pairs) +
                     " cell pairs within " + short_number (range) +
                     " µm of each other and their contact pushes = " +
                     describe_bytes (e.pairs_bytes);
          if (e.samples_bytes > 0)
            parts += ", " +
                     short_number (4.0 * s.field_samples * s.field_samples) +
                     " field samples × " +
                     short_number (ResourceEstimate::bytes_per_sample) +
                     " B = " + describe_bytes (e.samples_bytes);
          scene.values.fail (
            entry,
            "the scene would need about " + describe_bytes (e.peak_bytes ()) +
              " (" + parts + "), more than the " + describe_bytes (limit) +
              (given > 0 ? " of Scene/Memory limit"
                         : " of memory available (MemAvailable)") +
              (entry == "Scene/Memory limit"
                 ? "; raise Scene/Memory limit"
                 : "; lower this entry, or raise Scene/Memory limit"));
        }
      return e;
    }
  } // namespace


  SectionSpec
  Scene::full_schema ()
  {
    SectionSpec schema;
    declare_core (schema);
    declare_all_plugins<Effect> (schema);
    declare_all_plugins<Integrator> (schema);
    declare_all_plugins<Field> (schema);
    describe_plugins<Effect> (schema, "Scene", "Scene/Effects");
    describe_plugins<Integrator> (schema, "Scene", "Scene/Integrator");
    describe_plugins<Field> (schema, "Field", "Field/Type");
    return schema;
  }


  Scene
  Scene::load (const std::string              &prm_file,
               const std::vector<std::string> &overrides,
               std::vector<std::string>       &notes,
               const bool                      in_blocks_if_distributed)
  {
    std::vector<Assignment> assignments = read_prm_file (prm_file);
    // An empty file is a truncated or a wrong one far more often than a
    // wish for every default.
    if (assignments.empty ())
      throw InputError (
        prm_file + ": no entries (an empty or truncated scene file); a scene "
                   "sets at least its Scene/Effects, see doc/parameters.md");
    const auto        slash = prm_file.find_last_of ('/');
    const std::string scene_directory =
      slash == std::string::npos ? "" : prm_file.substr (0, slash + 1);
    for (const auto &text : overrides)
      {
        assignments.push_back (parse_override (text));
        assignments.back ().origin.directory = scene_directory;
      }
    refuse_duplicates (assignments);

    // What the scene names decides which sections exist.
    const auto effect_names =
      chosen_plugins<Effect> (assignments, "Scene/Effects", "", true);
    const auto integrator_name =
      chosen_plugins<Integrator> (assignments,
                                  "Scene/Integrator",
                                  "semi-implicit Euler",
                                  false);
    const auto field_name =
      chosen_plugins<Field> (assignments, "Field/Type", "none", false);

    Scene scene;
    scene.prm_file  = prm_file;
    scene.overrides = overrides;
    declare_core (scene.schema);
    for (const auto &name : effect_names)
      declare_plugin<Effect> (scene.schema, name);
    declare_plugin<Integrator> (scene.schema, integrator_name.front ());
    declare_plugin<Field> (scene.schema, field_name.front ());

    scene.values   = resolve_parameters (scene.schema,
                                       assignments,
                                       unused_plugin_section,
                                       notes);
    scene.settings = read_settings (scene.values, prm_file, notes);

    const auto create = [&] (const auto &registry, const std::string &name) {
      const auto &plugin = registry.get (name, "");
      auto        object = plugin.create (plugin.section.empty ()
                                     ? scene.values.section ("")
                                     : scene.values.section (plugin.section));
      return object;
    };
    // What the scene will cost, before its population or mesh exists.
    const ParameterValues cells = scene.values.section ("Cells");
    SurfaceMesh           shape = make_cell_shape (cells);
    scene.field = create (FieldRegistry::instance (), field_name.front ());
    const Chemoattractant chemo = read_chemoattractant (scene);

    for (const auto &name : effect_names)
      {
        scene.effects.push_back (create (EffectRegistry::instance (), name));
        scene.effects.back ()->name = name;
      }
    scene.integrator =
      create (IntegratorRegistry::instance (), integrator_name.front ());
    scene.estimate = estimate_resources (scene, shape, chemo);

    // On several ranks whose cells will be distributed, each builds one
    // block of them (by id), not the whole population: the first step's
    // rebuild gives every rank its part (scenes/cell_distribution.h).
    CellBlock block;
    if (in_blocks_if_distributed && mpi_ranks () > 1 &&
        scene.why_cells_replicated ().empty () &&
        requested_cells (cells) >= static_cast<unsigned long> (mpi_ranks ()))
      {
        block.part            = static_cast<unsigned long> (mpi_rank ());
        block.parts           = static_cast<unsigned long> (mpi_ranks ());
        scene.cells_in_blocks = true;
      }
    scene.population = build_population (
      cells,
      std::move (shape),
      scene.settings.random_seed,
      to_vec (scene.values.section ("Field").get_point ("Clump centre")),
      block);

    if (scene.integrator->needs_drag () && !(scene.settings.drag > 0))
      scene.values.fail ("Medium/Drag coefficient",
                         "must be positive with Scene/Integrator = '" +
                           scene.settings.integrator_name +
                           "', which moves nodes at F / γ");
    for (auto &effect : scene.effects)
      effect->initialize (scene.population);
    scene.field->initialize (scene.population, chemo);
    // Each effect answers for what it needs of the others.
    SceneChoices choices;
    choices.field_type         = scene.settings.field_name;
    choices.field_has_gradient = scene.field->has_chemoattractant ();
    for (const auto &effect : scene.effects)
      effect->check_scene (choices);
    if (scene.settings.two_way && !scene.field->supports_secretion ())
      scene.values.fail ("Coupling/Type",
                         "two-way coupling needs a field the cells can "
                         "secrete into (Field/Type = diffusion), not '" +
                           scene.settings.field_name + "'");

    const double limit = scene.stable_time_step ();
    if (scene.settings.time_step > limit &&
        scene.settings.time_step_control == TimeStepControl::refuse)
      {
        std::ostringstream allowed;
        allowed.precision (3);
        allowed << limit;
        scene.values.fail ("Scene/Time step",
                           "is above the explicit stability limit " +
                             allowed.str () +
                             " s of the named effects with this integrator; "
                             "set Scene/Time step <= " +
                             allowed.str () +
                             ", or Scene/Time step control = substep");
      }
    return scene;
  }


  std::string
  Scene::why_cells_replicated () const
  {
    if (integrator->is_quasi_static ())
      return "a quasi-static integrator relaxes all cells as one";
    for (const auto &effect : effects)
      if (!effect->distributes ())
        return "the effect '" + effect->name +
               "' does not support distributed cells";
    // A testing aid: the same run with replicated cells, to compare.
    const char *choice = std::getenv ("CELLO_CELLS_OVER_RANKS");
    if (choice && std::string (choice) == "replicated")
      return "CELLO_CELLS_OVER_RANKS=replicated";
    return "";
  }


  double
  Scene::stable_time_step () const
  {
    double stiffness = 0;
    for (const auto &effect : effects)
      stiffness += effect->stiffness (population);
    const double min_mass = population.masses.empty ()
                              ? 1.0
                              : *std::min_element (population.masses.begin (),
                                                   population.masses.end ());
    return integrator->stable_time_step (stiffness, min_mass, settings.drag);
  }
} // namespace cello
