// How a run ends (scenes/simulator.h): the step guards that stop a bad
// step, the failure dumps of the last good state, and summary.json.
#include <cello/base/mpi.h>
#include <cello/base/version.h>
#include <cello/output/atomic_file.h>
#include <cello/output/checkpoint_file.h>
#include <cello/output/vtk_output.h>
#include <cello/scenes/simulator.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>

namespace cello
{
  void
  Simulator::guard_forces (const StepContext &context) const
  {
    const std::string problem =
      guard.check_forces (scene.population, field_sample.values);
    if (problem.empty ())
      return;
    std::ostringstream message;
    message << located (context) << ": " << problem;
    throw RunError (message.str ());
  }


  void
  Simulator::guard_step (const StepContext &context)
  {
    const std::string problem =
      guard.check (scene.population, field_sample.values);
    if (problem.empty ())
      {
        guard.remember (scene.population,
                        context.step,
                        context.time + context.dt);
        return;
      }
    std::ostringstream message;
    message << located (context) << ": " << problem
            << "; shorten Scene/Time step or set Scene/Time step control = "
               "substep";
    throw RunError (message.str ());
  }


  // The last state that passed the guard, as cells (VTK) and as numbers,
  // the failed state beside it, and the field's state: enough to look at
  // and to restart from.
  std::string
  Simulator::write_failure_dump ()
  {
    const std::string dump = "failure";
    if (is_output_rank ())
      write_failed_cells (dump);
    mpi_barrier ();
    // The field's state as a checkpoint holds it (collective).
    StateArchive field_state;
    scene.field->save_state (field_state);
    const bool has_state = !field_state.reals.empty () ||
                           !field_state.integers.empty () ||
                           !field_state.texts.empty ();
    if (is_output_rank () && has_state)
      {
        CheckpointHeader header;
        header.version = version_string ();
        header.scene   = scene.settings.name;
        write_checkpoint_file (folder.file (dump + "/field.h5"),
                               field_state,
                               header);
      }
    return directory + "/" + dump + "/";
  }


  bool
  Simulator::write_failed_cells (const std::string &dump)
  {
    Population &p = scene.population;
    folder.folder (dump);
    write_cells_vtp (p, folder.file (dump + "/cells_failed.vtp"));
    // The last good state has the layout of the cells now unless they
    // were exchanged between ranks since (then only the failed state).
    if (guard.good_positions.size () != p.positions.size ())
      return false;
    std::swap (p.positions, guard.good_positions);
    std::swap (p.velocities, guard.good_velocities);
    write_cells_vtp (p, folder.file (dump + "/cells_last_good.vtp"));
    std::ostringstream csv;
    csv.precision (17);
    csv << "# step " << guard.good_step << ", t = " << guard.good_time
        << " s\ncell,node,x,y,z,vx,vy,vz\n";
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      if (p.owned[c])
        for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
          csv << p.id[c] << ',' << i - p.first_node[c] << ','
              << p.positions[i][0] << ',' << p.positions[i][1] << ','
              << p.positions[i][2] << ',' << p.velocities[i][0] << ','
              << p.velocities[i][1] << ',' << p.velocities[i][2] << '\n';
    std::swap (p.positions, guard.good_positions);
    std::swap (p.velocities, guard.good_velocities);
    write_file_atomically (folder.file (dump + "/state_last_good.csv"),
                           csv.str ());
    return true;
  }


  std::string
  Simulator::write_rank_failure (const std::string  &error,
                                 const unsigned long step,
                                 const double        time,
                                 const double        wall_seconds)
  {
    const int   rank    = mpi_rank ();
    std::string message = error;
    if (!write_files)
      return message;
    const std::string dump = "failure/rank-" + std::to_string (rank);
    try
      {
        const bool last_good = write_failed_cells (dump);
        message += "; the cells of MPI rank " + std::to_string (rank) +
                   (last_good ? " at their last good state (step " +
                                  std::to_string (guard.good_step) + ") and"
                              : "") +
                   " as they failed are in " + directory + "/" + dump + "/";
      }
    catch (const RunError &dump_error)
      {
        message += "; the failure dump could not be written either (" +
                   std::string (dump_error.what ()) + ")";
      }
    try
      {
        nlohmann::ordered_json summary =
          summary_header ("failed", message, step, time, wall_seconds);
        nlohmann::ordered_json cells_over_ranks;
        cells_over_ranks["ranks"]          = mpi_ranks ();
        cells_over_ranks["cells"]          = "distributed";
        cells_over_ranks["failed on rank"] = rank;
        summary["cells over ranks"]        = cells_over_ranks;
        write_file_atomically (
          folder.file ("summary.json"),
          summary.dump (2,
                        ' ',
                        false,
                        nlohmann::json::error_handler_t::replace) +
            "\n");
      }
    catch (const RunError &summary_error)
      {
        message += "; summary.json could not be written (" +
                   std::string (summary_error.what ()) + ")";
      }
    return message;
  }


  nlohmann::ordered_json
  Simulator::summary_header (const std::string  &status,
                             const std::string  &error,
                             const unsigned long steps,
                             const double        time,
                             const double        wall_seconds) const
  {
    const SceneSettings   &s = scene.settings;
    nlohmann::ordered_json summary;
    summary["scene"]       = s.name;
    summary["description"] = s.description;
    summary["status"]      = status;
    if (!error.empty ())
      summary["error"] = error;
    summary["cello version"]     = version_string ();
    summary["parameter file"]    = scene.prm_file;
    summary["effects"]           = s.effect_names;
    summary["integrator"]        = s.integrator_name;
    summary["field"]             = s.field.type;
    summary["postprocess"]       = s.output.postprocess;
    summary["cells"]             = total_cells;
    summary["nodes"]             = total_nodes;
    summary["steps"]             = steps;
    summary["time step"]         = s.time.time_step;
    summary["simulated time"]    = time;
    summary["wall time"]         = wall_seconds;
    nlohmann::ordered_json parts = nlohmann::ordered_json::object ();
    for (const auto &[name, seconds] : timings.all ())
      parts[name] = seconds;
    summary["timings"] = parts;
    return summary;
  }


  void
  Simulator::write_summary (const std::string  &status,
                            const std::string  &error,
                            const unsigned long steps,
                            const double        time,
                            const double        wall_seconds) const
  {
    if (!write_files)
      return;
    nlohmann::ordered_json summary =
      summary_header (status, error, steps, time, wall_seconds);
    const ResourceEstimate &e = scene.estimate;
    nlohmann::ordered_json  estimate;
    estimate["peak memory bytes"] = e.peak_bytes ();
    estimate["program bytes"]     = e.baseline_bytes;
    estimate["node-steps"]        = e.node_steps;
    estimate["field DoFs"]        = e.field_dofs;
    estimate["field DoF-steps"]   = e.field_dof_steps;
    estimate["output bytes"]      = e.disk_bytes ();
    summary["estimate"]           = estimate;
    summary["peak memory bytes"]  = peak_rss_bytes ();
    // The deterministic cost of what ran (the studies assert on it, not on
    // wall time): node-steps over every sub-step, field steps, DoF-steps.
    const Observables o          = observe ();
    double            field_dofs = 0, iterations = 0;
    for (const auto &[name, value] : o)
      {
        if (name == "field_dofs")
          field_dofs = value;
        if (name == "field_solver_iterations_total")
          iterations = value;
      }
    nlohmann::ordered_json work;
    // A static relaxation's iterations are node-steps too.
    work["node-steps"] =
      double (total_nodes) * double (substeps_total + relax_iterations);
    work["field steps"]             = field_steps;
    work["field DoF-steps"]         = field_dofs * double (field_steps);
    work["field solver iterations"] = iterations;
    // The broad phase's runs: the pair list is kept while the cells move
    // less than its skin (cells/cell_pair_list.h).
    work["pair searches"] = pair_list.n_builds ();
    summary["work"]       = work;
    // Where the cells were (scenes/cell_distribution.h): rank 0's view.
    const int              ranks = mpi_ranks ();
    nlohmann::ordered_json cells_over_ranks;
    cells_over_ranks["ranks"] = ranks;
    cells_over_ranks["cells"] = distributed () ? "distributed"
                                : ranks > 1    ? "replicated"
                                               : "one rank";
    if (!distribution.replicated_because ().empty ())
      cells_over_ranks["replicated because"] =
        distribution.replicated_because ();
    if (distributed ())
      {
        // Whether each rank built only its block of the cells, or all.
        cells_over_ranks["built"] =
          scene.cells_in_blocks ? "in blocks" : "whole on every rank";
        if (scene.cells_in_blocks)
          cells_over_ranks["cells built per rank"] = built_per_rank;
        cells_over_ranks["ownership"] =
          !scene.settings.parallel.cells_follow_field ? "balanced"
          : scene.field->partitioned ()
            ? "field partition"
            : "balanced (the field is not split over the ranks)";
        cells_over_ranks["rebuilds"] = distribution.n_rebuilds ();
        cells_over_ranks["cells migrated as they moved"] =
          distribution.migrations ();
        cells_over_ranks["ghost refresh bytes sent by rank 0"] =
          distribution.ghost_bytes_sent ();
        const CellDistribution::Traffic traffic  = distribution.traffic ();
        cells_over_ranks["ghost cells per rank"] = traffic.ghosts_per_rank;
        cells_over_ranks["ghost refresh bytes per step"] =
          traffic.refresh_bytes;
        cells_over_ranks["largest part over the mean part"] =
          traffic.largest_part;
        const unsigned long sent = sum_over_ranks (scene.field->points_sent ());
        cells_over_ranks["field points sent to other ranks per sample"] =
          field_samplings > 0 ? double (sent) / double (field_samplings) : 0.0;
      }
    summary["cells over ranks"]        = cells_over_ranks;
    nlohmann::ordered_json observables = nlohmann::ordered_json::object ();
    for (const auto &[name, value] : o)
      observables[name] = value;
    summary["observables"] = observables;
    if (!is_output_rank ())
      return;
    write_file_atomically (
      folder.file ("summary.json"),
      summary.dump (2, ' ', false, nlohmann::json::error_handler_t::replace) +
        "\n");
  }
} // namespace cello
