// Section Output (scenes/scene_settings.h): what a run writes, where, and
// its checkpoints.
#include <cello/base/exceptions.h>
#include <cello/scenes/scene_settings.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  void
  OutputSettings::declare (SectionSpec &output)
  {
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
                    "time. A SIGINT, SIGTERM or SIGHUP also writes one when "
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
  }


  void
  OutputSettings::read (const ParameterValues &output,
                        const TimeSettings    &time,
                        const std::string     &scene_name)
  {
    directory               = output.get ("Directory");
    write_vtk               = output.get_bool ("VTK");
    checkpoint_wall_minutes = output.get_double ("Checkpoint wall interval");
    checkpoints_kept =
      static_cast<unsigned int> (output.get_integer ("Checkpoints kept"));
    const double interval  = output.get_double ("Checkpoint interval");
    const double time_step = time.time_step;
    const double every     = interval / time_step;
    if (interval > 0 && time_step > 0 &&
        (every < 1 - 1e-9 ||
         std::abs (every - std::round (every)) > 1e-9 * every))
      output.fail (
        "Checkpoint interval",
        "is not a whole multiple of Scene/Time step = " +
          short_number (time_step) +
          " s (checkpoints come at the end of steps); the nearest are " +
          short_number (std::max (1.0, std::floor (every)) * time_step) +
          " and " +
          short_number (std::max (1.0, std::ceil (every)) * time_step) + " s");
    checkpoint_every           = interval > 0 && time_step > 0
                                   ? static_cast<unsigned long> (std::round (every))
                                   : 0;
    const std::string format   = output.get ("Format");
    cells_vtk                  = format != "hdf5";
    cells_hdf5                 = format != "vtk";
    const std::string encoding = output.get ("VTK encoding");
    vtk_encoding               = encoding == "ascii"    ? VtkEncoding::ascii
                                 : encoding == "binary" ? VtkEncoding::binary
                                                        : VtkEncoding::compressed;
    field_samples =
      static_cast<unsigned int> (output.get_integer ("Field samples"));
    field_sample_annulus = output.get_reals ("Field sample annulus");
    if (!(field_sample_annulus[0] < field_sample_annulus[1]))
      output.fail ("Field sample annulus", "give inner < outer radius");
    postprocess = output.get_list ("Postprocess");
    for (const auto &script : postprocess)
      if (script.empty () || script.find ('/') != std::string::npos ||
          script.size () < 4 || script.substr (script.size () - 3) != ".py")
        output.fail ("Postprocess",
                     "'" + script +
                       "' is not the name of a script in postprocess/ "
                       "(like 'plot_statistics.py')");
    if (directory.empty ())
      directory = "output/" + scene_name;
  }
} // namespace cello
