#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>
#include <cello/base/threads.h>
#include <cello/base/version.h>
#include <cello/output/atomic_file.h>
#include <cello/output/progress_line.h>
#include <cello/output/vtk_output.h>
#include <cello/scenes/interruption.h>
#include <cello/scenes/simulator.h>

#include <nlohmann/json.hpp>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numeric>
#include <sstream>

namespace cello
{
  namespace
  {
    // A run may be one of several MPI ranks (mpi_running() and the rank
    // in scenes/cell_distribution.h): each holds the cells it owns or
    // all of them, and rank 0 alone writes files but the pieces of
    // distributed cells' frames.

    void
    mpi_barrier ()
    {
      if (mpi_running ())
        MPI_Barrier (MPI_COMM_WORLD);
    }

    // How far apart two cells the sorting measurement relates can be: a
    // rank must hold, as ghosts, the cells its own cells may touch.
    double
    sorting_range (const Scene &scene)
    {
      const ParameterValues sorting = scene.values.section ("Sorting");
      return sorting.get_bool ("Statistics")
               ? sorting.get_double ("Contact gap")
               : 0.0;
    }

    // The signal any rank received (mpirun forwards SIGINT and SIGTERM to
    // every rank, not at the same instant), so that all stop after the
    // same step.
    int
    signal_on_any_rank ()
    {
      int signal = InterruptionHandlers::received ();
      int size   = 1;
      if (mpi_running ())
        MPI_Comm_size (MPI_COMM_WORLD, &size);
      if (size > 1)
        MPI_Allreduce (MPI_IN_PLACE,
                       &signal,
                       1,
                       MPI_INT,
                       MPI_MAX,
                       MPI_COMM_WORLD);
      return signal;
    }
  } // namespace


  bool
  is_output_rank ()
  {
    return mpi_rank () == 0;
  }


  bool
  launched_on_several_ranks ()
  {
    for (const char *variable :
         {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
      if (const char *size = std::getenv (variable))
        return std::atoi (size) > 1;
    return false;
  }


  bool
  is_lead_process ()
  {
    if (mpi_running ())
      return mpi_rank () == 0;
    for (const char *variable :
         {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
      if (const char *rank = std::getenv (variable))
        return std::string (rank) == "0";
    return true;
  }


  Simulator::Simulator (Scene &scene, const RunOptions &options)
    : scene (scene)
    , directory (options.output_directory.empty ()
                   ? scene.settings.output_directory
                   : options.output_directory)
    , show_progress (options.show_progress)
    , write_files (options.write_files)
    , max_steps (options.max_steps)
    , field_part (timings.part ("field"))
    , integration_part (timings.part ("integration"))
    , constraints_part (timings.part ("constraints"))
    , output_part (timings.part ("output"))
    , distribution (scene.population,
                    scene.effects,
                    scene.why_cells_replicated (),
                    sorting_range (scene),
                    scene.cells_in_blocks)
    , guard (scene.population)
    , sorting (scene.values.section ("Sorting"))
  {
    if (scene.settings.cells_follow_field && scene.field->partitioned ())
      distribution.follow ([this] (const std::vector<Vec3> &centres) {
        return this->scene.field->owning_ranks (centres);
      });
    restart     = options.restart;
    total_cells = scene.population.n_cells ();
    total_nodes = scene.population.n_nodes ();
    if (scene.cells_in_blocks)
      {
        // Each rank built one block of the cells: the counts of all.
        built_per_rank.assign (std::size_t (mpi_ranks ()), 0);
        MPI_Allgather (&total_cells,
                       1,
                       MPI_UNSIGNED,
                       built_per_rank.data (),
                       1,
                       MPI_UNSIGNED,
                       MPI_COMM_WORLD);
        unsigned int nodes = total_nodes;
        MPI_Allreduce (&nodes,
                       &total_nodes,
                       1,
                       MPI_UNSIGNED,
                       MPI_SUM,
                       MPI_COMM_WORLD);
        total_cells =
          std::accumulate (built_per_rank.begin (), built_per_rank.end (), 0u);
      }
    for (const auto &effect : scene.effects)
      {
        force_parts.push_back (timings.part ("forces/" + effect->name));
        after_parts.push_back (timings.part ("after step/" + effect->name));
      }
    guard_part = timings.part ("guards");
    pair_part  = timings.part ("pair search");
    if (distributed ())
      exchange_part = timings.part ("cell exchange");
    if (scene.integrator->is_quasi_static ())
      static_part = timings.part ("static solver");
    if (scene.settings.time_step_control == TimeStepControl::substep ||
        scene.settings.time_step_control == TimeStepControl::adaptive)
      stability_part = timings.part ("stability limit");
    if (sorting.enabled ())
      sorting_part = timings.part ("sorting");
    for (auto &effect : scene.effects)
      if (effect->is_constraint ())
        constraints.push_back (effect.get ());
    std::stable_sort (constraints.begin (),
                      constraints.end (),
                      [] (const Effect *a, const Effect *b) {
                        return a->constraint_order () < b->constraint_order ();
                      });
    unconstrained_positions.resize (scene.population.n_nodes ());
    const Population &p = scene.population;
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      {
        unsigned int top = p.first_node[c];
        for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
          if (p.positions[i][2] > p.positions[top][2])
            top = i;
        apical_node.push_back (top);
        if (int (p.type[c]) != p.clump_type ())
          migrating_cells.push_back (c);
      }
    field_sample.clump_centre =
      to_vec (scene.values.section ("Field").get_point ("Clump centre"));
  }


  void
  Simulator::step_cells (const StepContext &step_context)
  {
    Population &p       = scene.population;
    StepContext context = step_context;
    context.force_time =
      scene.integrator->force_time (context.time, context.dt);
    context.pairs = &pair_list;
    compute_forces (context);
    // The forces are checked before anything moves by them, so that a
    // non-finite force is reported as such, not as its consequences.
    if (scene.settings.step_guards)
      {
        ScopedTimer timer (timings, guard_part);
        guard_forces (context);
      }
    // A quasi-static relaxation moves by the forces the constraints leave
    // (F⊥): the raw forces carry the constraints' reactions (a pressure, a
    // tension), which the projection after the move takes off again but
    // which would steer FIRE's power and mixing and leave it circling a
    // residual of about 1e-5 of them.
    if (scene.integrator->is_quasi_static () && !constraints.empty ())
      {
        ScopedTimer timer (timings, static_part);
        project_forces (context);
        std::swap (p.forces, projected_forces);
      }
    {
      ScopedTimer timer (timings, integration_part);
      scene.integrator->advance (p, context.dt, scene.settings.drag);
    }
    if (!constraints.empty ())
      {
        ScopedTimer timer (timings, constraints_part);
        unconstrained_positions.resize (p.n_nodes ());
        Vec3 *x = p.positions.data (), *v = p.velocities.data (),
             *free = unconstrained_positions.data ();
        parallel_over_nodes (p.n_nodes (), 1.0, [=] (long begin, long end) {
          std::copy (x + begin, x + end, free + begin);
        });
        impose_constraints (context);
        // The imposed displacements become part of the velocity.
        const double inverse_dt = 1.0 / context.dt;
        parallel_over_nodes (p.n_nodes (), 2.0, [=] (long begin, long end) {
          for (long i = begin; i < end; ++i)
            v[i] += (x[i] - free[i]) * inverse_dt;
        });
      }
    // The ghosts were stepped without all their neighbours: their owners'
    // results replace them before anything reads them.
    if (distributed ())
      {
        ScopedTimer timer (timings, exchange_part);
        distribution.refresh_ghosts ();
      }
    update_pairs ();
    pairs_match_positions = true;
    for (std::size_t e = 0; e < scene.effects.size (); ++e)
      {
        ScopedTimer timer (timings, after_parts[e]);
        scene.effects[e]->after_step (p, context);
      }
    if (scene.settings.step_guards)
      {
        ScopedTimer timer (timings, guard_part);
        guard_step (context);
      }
  }


  void
  Simulator::update_pairs ()
  {
    ScopedTimer timer (timings, pair_part);
    pair_list.update (scene.population);
  }


  void
  Simulator::cells_changed (const unsigned long step, const double time)
  {
    const Population &p = scene.population;
    pair_list.invalidate ();
    pairs_match_positions = false;
    unconstrained_positions.resize (p.n_nodes ());
    migrating_cells.clear ();
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      if (int (p.type[c]) != p.clump_type ())
        migrating_cells.push_back (c);
    guard.remember (p, step, time);
  }


  void
  Simulator::gather_cells (const unsigned long step, const double time)
  {
    if (!distributed ())
      return;
    ScopedTimer timer (timings, exchange_part);
    distribution.gather ({&field_sample, &apical_node});
    cells_changed (step, time);
  }


  // Scene::stable_time_step() over all cells: with cells distributed,
  // each effect's bound and the smallest mass are taken over the ranks.
  double
  Simulator::stable_time_step () const
  {
    if (!distributed ())
      return scene.stable_time_step ();
    const Population   &p = scene.population;
    std::vector<double> bounds;
    for (const auto &effect : scene.effects)
      bounds.push_back (effect->stiffness (p));
    bounds.push_back (p.masses.empty () ? -INFINITY
                                        : -*std::min_element (p.masses.begin (),
                                                              p.masses.end ()));
    MPI_Allreduce (MPI_IN_PLACE,
                   bounds.data (),
                   int (bounds.size ()),
                   MPI_DOUBLE,
                   MPI_MAX,
                   MPI_COMM_WORLD);
    double stiffness = 0;
    for (std::size_t e = 0; e + 1 < bounds.size (); ++e)
      stiffness += bounds[e];
    const double min_mass =
      std::isfinite (bounds.back ()) ? -bounds.back () : 1;
    return scene.integrator->stable_time_step (stiffness,
                                               min_mass,
                                               scene.settings.drag);
  }


  double
  Simulator::max_over_ranks (double value) const
  {
    if (distributed ())
      MPI_Allreduce (MPI_IN_PLACE,
                     &value,
                     1,
                     MPI_DOUBLE,
                     MPI_MAX,
                     MPI_COMM_WORLD);
    return value;
  }


  void
  Simulator::compute_forces (const StepContext &context)
  {
    Population &p = scene.population;
    {
      ScopedTimer timer (timings, integration_part);
      Vec3       *F = p.forces.data ();
      parallel_over_nodes (p.n_nodes (), 1.0, [=] (long begin, long end) {
        std::fill (F + begin, F + end, Vec3::Zero ());
      });
    }
    // The pair list was brought up to the positions at the end of the
    // last step, and nothing has moved them since: its boxes are the ones
    // update_pairs() would compute again.
    if (!pairs_match_positions)
      update_pairs ();
    pairs_match_positions = false;
    for (std::size_t e = 0; e < scene.effects.size (); ++e)
      {
        ScopedTimer timer (timings, force_parts[e]);
        scene.effects[e]->add_forces (p, context);
      }
  }


  void
  Simulator::impose_constraints (const StepContext &context)
  {
    Population &p    = scene.population;
    Vec3 *const held = p.held_direction.data ();
    parallel_over_nodes (p.n_nodes (), 0.5, [=] (long begin, long end) {
      std::fill (held + begin, held + end, Vec3::Zero ());
    });
    double        residual  = 0;
    unsigned int  iteration = 0;
    const Effect *worst     = nullptr;
    do
      {
        residual = 0;
        for (Effect *constraint : constraints)
          {
            const double r = constraint->impose (p, context);
            if (r >= residual)
              {
                residual = r;
                worst    = constraint;
              }
          }
        // Every rank makes as many passes as one rank would.
        residual = max_over_ranks (residual);
        ++iteration;
    } while (residual > scene.settings.constraint_tolerance &&
             iteration < scene.settings.constraint_iterations);
    constraint_passes += iteration;
    ++constrained_steps;
    if (residual > scene.settings.constraint_tolerance)
      {
        std::ostringstream message;
        message << "step " << context.step << " (t = " << context.time
                << " s): the constraints did not converge in " << iteration
                << " iterations (residual " << residual << " of '"
                << worst->name << "'"
                << (worst->worst_place ().empty ()
                      ? std::string ()
                      : " at " + worst->worst_place ())
                << ", tolerance " << scene.settings.constraint_tolerance
                << "); shorten Scene/Time step or raise "
                   "Constraints/Maximum iterations";
        throw RunError (message.str ());
      }
  }


  // The forces left after the constraints' reactions, F⊥, into
  // projected_forces: the constraints imposed after a small move ±ε F leave
  // the moves ±ε F⊥ + O(ε²), and their central difference is F⊥ to O(ε²).
  // ε moves the node with the largest force by 1e-6 of the population's
  // extent: far below any mesh length, far above what the constraints'
  // tolerances leave alone. Returns max |F⊥|; positions unchanged.
  double
  Simulator::project_forces (const StepContext &context)
  {
    Population &p       = scene.population;
    double      largest = 0;
    Vec3        low = p.positions[0], high = p.positions[0];
    for (unsigned int i = 0; i < p.n_nodes (); ++i)
      {
        if (p.mobility[i] > 0)
          largest = std::max (largest, p.forces[i].norm ());
        low  = low.cwiseMin (p.positions[i]);
        high = high.cwiseMax (p.positions[i]);
      }
    projected_forces = p.forces;
    if (largest == 0 || constraints.empty ())
      return largest;
    const double epsilon = 1e-6 * (high - low).norm () / largest;
    saved_positions      = p.positions;
    const auto moved     = [&] (const double e) {
      p.positions = saved_positions;
      for (unsigned int i = 0; i < p.n_nodes (); ++i)
        if (p.mobility[i] > 0)
          p.positions[i] += e * p.forces[i];
      impose_constraints (context);
    };
    moved (epsilon);
    projected_forces = p.positions;
    moved (-epsilon);
    double residual = 0;
    for (unsigned int i = 0; i < p.n_nodes (); ++i)
      {
        projected_forces[i] =
          (projected_forces[i] - p.positions[i]) / (2 * epsilon);
        residual = std::max (residual, projected_forces[i].norm ());
      }
    p.positions = saved_positions;
    return residual;
  }


  // max_i Σ_effects |F_e,i|: the forces in play at a node, the scale of
  // the static solver's tolerance (at equilibrium the total is zero, its
  // parts are not). Leaves the total forces in population.forces.
  double
  Simulator::force_scale (const StepContext &step_context)
  {
    Population &p       = scene.population;
    StepContext context = step_context;
    context.pairs       = &pair_list;
    update_pairs ();
    {
      ScopedTimer timer (timings, static_part);
      force_norms.assign (p.n_nodes (), 0.0);
      for (std::size_t e = 0; e < scene.effects.size (); ++e)
        {
          for (auto &f : p.forces)
            f.setZero ();
          scene.effects[e]->add_forces (p, context);
          for (unsigned int i = 0; i < p.n_nodes (); ++i)
            if (p.mobility[i] > 0)
              force_norms[i] += p.forces[i].norm ();
        }
    }
    compute_forces (context);
    return force_norms.empty ()
             ? 0
             : *std::max_element (force_norms.begin (), force_norms.end ());
  }


  // Scene/Integrator = static: the load step ending at context.time + dt,
  // relaxed by the integrator's pseudo-dynamics until the force left
  // after the constraints is below its tolerance times the forces in play
  // (checked every 10 iterations).
  void
  Simulator::relax (const StepContext &context)
  {
    Integrator &integrator = *scene.integrator;
    double      stiffness  = 0;
    for (const auto &effect : scene.effects)
      stiffness += effect->stiffness (scene.population);
    integrator.start_relaxation (stiffness);
    StepContext sub        = context;
    sub.time               = context.time + context.dt;
    double        residual = 0, best = INFINITY;
    unsigned long k = 0, best_at = 0;
    bool          stalled = false;
    for (k = 1; k <= integrator.maximum_iterations (); ++k)
      {
        sub.dt = integrator.pseudo_step ();
        step_cells (sub);
        if (k % 10 == 0)
          {
            sub.force_time     = integrator.force_time (sub.time, sub.dt);
            const double scale = force_scale (sub);
            {
              ScopedTimer timer (timings, static_part);
              residual = scale > 0 ? project_forces (sub) / scale : 0;
            }
            if (residual <= integrator.force_tolerance ())
              break;
            // A solve that has not cut its best residual by 1 % in 5,000
            // iterations, nor in as many as it took to reach that best,
            // makes no progress (a load with no equilibrium: gravity with
            // nothing to hold the cells): stop it now rather than after
            // Maximum iterations. The second window lets a slow but
            // steady solve go on (a fine mesh near buckling, whose softest
            // mode FIRE resolves last).
            if (residual < 0.99 * best)
              {
                best    = residual;
                best_at = k;
              }
            if (k - best_at >= std::max (5000UL, best_at))
              {
                stalled = true;
                break;
              }
          }
      }
    relax_iterations += std::min (k, integrator.maximum_iterations ());
    relax_iterations_largest =
      std::max (relax_iterations_largest,
                std::min (k, integrator.maximum_iterations ()));
    if (residual > integrator.force_tolerance ())
      {
        std::ostringstream message;
        message << "step " << context.step << " (t = " << context.time
                << " s): the static solve did not reach Static/Relative "
                   "force tolerance = "
                << integrator.force_tolerance () << " in "
                << std::min (k, integrator.maximum_iterations ())
                << " iterations"
                << (stalled ? " (no progress in the last " +
                                std::to_string (k - best_at) + ")"
                            : "")
                << " (the largest force left is " << residual
                << " of the forces in play at a node); raise Static/Maximum "
                   "iterations, or the scene has no equilibrium under this "
                   "load";
        throw RunError (message.str ());
      }
    for (auto &v : scene.population.velocities)
      v.setZero ();
    ++n_cell_steps;
  }


  // Scene/Time step control: the step is cut into the fewest equal
  // sub-steps below Stability fraction × the stability limit (computed
  // once for substep, at every step for adaptive, where the fastest node
  // of the last sub-step also bounds them through Maximum node
  // displacement). The output and coupling times stay on the grid of
  // Scene/Time step.
  void
  Simulator::advance_cells (const StepContext &context)
  {
    if (scene.integrator->is_quasi_static ())
      {
        relax (context);
        return;
      }
    const SceneSettings &s = scene.settings;
    unsigned long        m = 1;
    if (s.time_step_control == TimeStepControl::substep ||
        s.time_step_control == TimeStepControl::adaptive)
      {
        if (s.time_step_control == TimeStepControl::adaptive ||
            stability_limit == 0)
          {
            ScopedTimer timer (timings, stability_part);
            stability_limit = stable_time_step ();
          }
        m = static_cast<unsigned long> (std::ceil (
          context.dt / (s.stability_fraction * stability_limit) - 1e-12));
        if (s.time_step_control == TimeStepControl::adaptive &&
            s.maximum_node_displacement > 0)
          {
            double fastest = 0;
            for (const Vec3 &v : scene.population.velocities)
              fastest = std::max (fastest, v.squaredNorm ());
            fastest = max_over_ranks (fastest);
            m       = std::max<unsigned long> (m,
                                         static_cast<unsigned long> (std::ceil (
                                           std::sqrt (fastest) * context.dt /
                                             s.maximum_node_displacement -
                                           1e-12)));
          }
        m = std::max<unsigned long> (m, 1);
        if (m > maximum_substeps_allowed)
          {
            std::ostringstream message;
            message << "step " << context.step << " (t = " << context.time
                    << " s) would need " << m << " sub-steps (stability limit "
                    << stability_limit
                    << " s); the forces are too stiff for Scene/Time step = "
                    << context.dt;
            throw RunError (message.str ());
          }
      }
    StepContext sub = context;
    sub.dt          = context.dt / double (m);
    for (unsigned long j = 0; j < m; ++j)
      {
        sub.time = context.time + double (j) * sub.dt;
        step_cells (sub);
      }
    ++n_cell_steps;
    substeps_total += m;
    substeps_largest = std::max (substeps_largest, m);
  }


  void
  Simulator::guard_forces (const StepContext &context) const
  {
    const std::string problem =
      guard.check_forces (scene.population, field_sample.values);
    if (problem.empty ())
      return;
    std::ostringstream message;
    message << "step " << context.step << " (t = " << context.time
            << " s): " << problem;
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
    message << "step " << context.step << " (t = " << context.time
            << " s): " << problem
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
    const std::string dump = directory + "/failure";
    if (is_output_rank ())
      write_failed_cells (dump);
    mpi_barrier ();
    scene.field->save (dump + "/field");
    return dump + "/";
  }


  bool
  Simulator::write_failed_cells (const std::string &dump)
  {
    Population     &p = scene.population;
    std::error_code error;
    std::filesystem::create_directories (dump, error);
    write_cells_vtp (p, dump + "/cells_failed.vtp");
    // The last good state has the layout of the cells now unless they
    // were exchanged between ranks since (then only the failed state).
    if (guard.good_positions.size () != p.positions.size ())
      return false;
    std::swap (p.positions, guard.good_positions);
    std::swap (p.velocities, guard.good_velocities);
    write_cells_vtp (p, dump + "/cells_last_good.vtp");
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
    write_file_atomically (dump + "/state_last_good.csv", csv.str ());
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
    const std::string dump =
      directory + "/failure/rank-" + std::to_string (rank);
    try
      {
        const bool last_good = write_failed_cells (dump);
        message += "; the cells of MPI rank " + std::to_string (rank) +
                   (last_good ? " at their last good state (step " +
                                  std::to_string (guard.good_step) + ") and"
                              : "") +
                   " as they failed are in " + dump + "/";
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
        write_file_atomically (directory + "/summary.json",
                               summary.dump (2) + "\n");
      }
    catch (const RunError &summary_error)
      {
        message += "; summary.json could not be written (" +
                   std::string (summary_error.what ()) + ")";
      }
    return message;
  }


  void
  Simulator::advance_field (const double start, const double dt)
  {
    if (scene.settings.two_way)
      update_secretion ();
    ScopedTimer timer (timings, field_part);
    scene.field->advance (start, dt);
    ++field_steps;
  }


  void
  Simulator::update_secretion ()
  {
    const Population &p = scene.population;
    secretion_points.clear ();
    secretion_rates.clear ();
    // Per point, its cell's id and its node's place in the cell: the
    // order one rank lists the sources in.
    std::vector<std::pair<unsigned int, unsigned int>> keys;
    for (const unsigned int c : migrating_cells)
      {
        if (!p.owned[c])
          continue; // the owner's to release
        const std::size_t first = secretion_points.size ();
        for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
          if (p.positions[i][2] <= scene.settings.footprint_height)
            {
              secretion_points.push_back (p.positions[i]);
              keys.emplace_back (p.id[c], i - p.first_node[c]);
            }
        const std::size_t n = secretion_points.size () - first;
        secretion_rates.insert (secretion_rates.end (),
                                n,
                                scene.settings.secretion_rate / double (n));
      }
    ScopedTimer timer (timings, field_part);
    // Distributed cells: each rank passes its own sources, and the field
    // sends them where they are released (only a field that supports
    // secretion is called here, and each such field takes per-rank
    // sources).
    if (distributed ())
      scene.field->set_secretion_of_own_points (secretion_points,
                                                secretion_rates,
                                                keys);
    else
      scene.field->set_secretion (secretion_points, secretion_rates);
  }


  void
  Simulator::sample_field ()
  {
    // Distributed cells and a field that evaluates each rank's own points:
    // a rank's nodes (its ghosts' too) go only where the field's mesh
    // holds them.
    if (distribution.spread () && scene.field->evaluation_is_collective () &&
        scene.field->evaluates_own_points ())
      {
        ScopedTimer timer (timings, field_part);
        ++field_samplings;
        scene.field->values_and_gradients_of_own_points (
          scene.population.positions,
          field_sample.values,
          field_sample.gradients);
        return;
      }
    if (distributed () && scene.field->evaluation_is_collective ())
      {
        // The field wants the same points on every rank: all ranks' nodes,
        // of which this rank keeps its own values.
        std::vector<double> mine, all;
        {
          ScopedTimer timer (timings, exchange_part);
          for (const Vec3 &x : scene.population.positions)
            mine.insert (mine.end (), x.data (), x.data () + 3);
          all = gather_over_ranks (mine, &sample_offset);
        }
        ScopedTimer         timer (timings, field_part);
        std::vector<Vec3>   points (all.size () / 3);
        std::vector<double> values;
        std::vector<Vec3>   gradients;
        for (std::size_t k = 0; k < points.size (); ++k)
          points[k] = Vec3 (all[3 * k], all[3 * k + 1], all[3 * k + 2]);
        scene.field->values_and_gradients (points, values, gradients);
        const std::size_t first = sample_offset / 3,
                          n     = scene.population.n_nodes ();
        field_sample.values.assign (values.begin () + first,
                                    values.begin () + first + n);
        field_sample.gradients.assign (gradients.begin () + first,
                                       gradients.begin () + first + n);
        return;
      }
    ScopedTimer timer (timings, field_part);
    scene.field->values_and_gradients (scene.population.positions,
                                       field_sample.values,
                                       field_sample.gradients);
  }


  // A polar midpoint grid on the sample annulus: n radii × 4n angles. The
  // field's own evaluation is collective (MPI), so every rank takes part;
  // rank 0 writes.
  void
  Simulator::write_field_samples () const
  {
    if (!write_files)
      return;
    const unsigned int  n      = scene.settings.field_samples;
    const double        r0     = scene.settings.field_sample_annulus[0];
    const double        r1     = scene.settings.field_sample_annulus[1];
    const double        dr     = (r1 - r0) / n;
    const double        dtheta = 2 * M_PI / (4 * n);
    std::vector<Vec3>   points;
    std::vector<double> weights;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < 4 * n; ++j)
        {
          const double r = r0 + (i + 0.5) * dr, theta = (j + 0.5) * dtheta;
          points.push_back (
            field_sample.clump_centre +
            Vec3 (r * std::cos (theta), r * std::sin (theta), 0));
          points.back ()[2] = 0;
          weights.push_back (r * dr * dtheta);
        }
    std::vector<double> values;
    std::vector<Vec3>   gradients;
    if (mpi_ranks () > 1 && scene.field->evaluates_own_points ())
      {
        // Each rank evaluates a block of the samples as its own points
        // (the path distributed cells sample by), and all blocks are
        // joined in rank order, which is the points' order.
        const std::size_t n = points.size (), r = mpi_rank (),
                          size = mpi_ranks ();
        const std::vector<Vec3> mine (points.begin () + long (n * r / size),
                                      points.begin () +
                                        long (n * (r + 1) / size));
        scene.field->values_and_gradients_of_own_points (mine,
                                                         values,
                                                         gradients);
        std::vector<double> results;
        for (std::size_t k = 0; k < mine.size (); ++k)
          results.insert (results.end (),
                          {values[k], gradients[k][0], gradients[k][1]});
        results = gather_over_ranks (results);
        values.resize (n);
        gradients.resize (n);
        for (std::size_t k = 0; k < n; ++k)
          {
            values[k]    = results[3 * k];
            gradients[k] = Vec3 (results[3 * k + 1], results[3 * k + 2], 0);
          }
      }
    else
      scene.field->values_and_gradients (points, values, gradients);
    if (!is_output_rank ())
      return;
    std::ostringstream csv;
    csv.precision (17);
    csv << "x,y,weight,c,gx,gy\n";
    for (std::size_t k = 0; k < points.size (); ++k)
      csv << points[k][0] << ',' << points[k][1] << ',' << weights[k] << ','
          << values[k] << ',' << gradients[k][0] << ',' << gradients[k][1]
          << '\n';
    write_file_atomically (directory + "/field_samples.csv", csv.str ());
  }


  Observables
  Simulator::observe (Tally *tally) const
  {
    // Every column is a reduction over the cells each rank owns (all of
    // them on one rank or replicated), exact whatever the order
    // (output/tally.h): a cell's nodes are summed in its own order, which
    // no rank changes, and the cells' parts are added exactly.
    const Population &p = scene.population;
    Tally             t;
    Tally::Column    *centroid[3], *velocity[3];
    for (unsigned int d = 0; d < 3; ++d)
      centroid[d] = &t.ratio (std::string ("mean_centroid_") + "xyz"[d]);
    for (unsigned int d = 0; d < 3; ++d)
      velocity[d] = &t.ratio (std::string ("mean_velocity_") + "xyz"[d]);
    Tally::Column &speed   = t.ratio ("mean_node_speed");
    Tally::Column &kinetic = t.sum ("kinetic_energy");
    Tally::Column &volume  = t.sum ("total_volume");
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      {
        if (!p.owned[c])
          continue;
        const Vec3 x = p.centroid (c);
        Vec3       v = Vec3::Zero ();
        double     s = 0, k = 0;
        for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
          {
            v += p.velocities[i];
            s += p.velocities[i].norm ();
            k += 0.5 * p.masses[i] * p.velocities[i].squaredNorm ();
          }
        const double n = p.first_node[c + 1] - p.first_node[c];
        for (unsigned int d = 0; d < 3; ++d)
          {
            centroid[d]->add (x[d], 1);
            velocity[d]->add (v[d], n);
          }
        speed.add (s, n);
        kinetic.add (k);
        volume.add (p.volume (c));
      }
    // Migration: cells outside the clump, in the substrate plane.
    Tally::Column &distance   = t.ratio ("mean_distance_to_clump");
    Tally::Column &cell_speed = t.ratio ("mean_cell_speed");
    for (const unsigned int c : migrating_cells)
      {
        if (!p.owned[c])
          continue;
        Vec3 d = p.centroid (c) - field_sample.clump_centre;
        d[2]   = 0;
        Vec3 v = Vec3::Zero ();
        for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
          v += p.velocities[i];
        distance.add (d.norm (), 1);
        cell_speed.add (v.norm () / (p.first_node[c + 1] - p.first_node[c]), 1);
      }
    Tally::Column &top = t.maximum ("top_node_z");
    for (unsigned int i = 0; i < p.n_nodes (); ++i)
      if (p.node_owned[i])
        top.add (p.positions[i][2]);
    Tally::Column &apical = t.ratio ("apical_node_z");
    for (unsigned int c = 0; c < apical_node.size (); ++c)
      if (p.owned[c])
        apical.add (p.positions[apical_node[c]][2], 1);
    // The time loop's counts are the same on every rank.
    if (scene.settings.time_step_control == TimeStepControl::substep ||
        scene.settings.time_step_control == TimeStepControl::adaptive)
      {
        t.value ("substeps_per_step",
                 n_cell_steps > 0
                   ? double (substeps_total) / double (n_cell_steps)
                   : 0.0);
        t.value ("substeps_largest", double (substeps_largest));
      }
    if (scene.integrator->is_quasi_static ())
      {
        t.value ("static_iterations_per_step",
                 n_cell_steps > 0
                   ? double (relax_iterations) / double (n_cell_steps)
                   : 0.0);
        t.value ("static_iterations_largest",
                 double (relax_iterations_largest));
      }
    if (!constraints.empty ())
      t.value ("constraint_passes_per_step",
               constrained_steps > 0
                 ? double (constraint_passes) / double (constrained_steps)
                 : 0.0);
    for (const auto &effect : scene.effects)
      effect->report (p, t);
    // (Timed with the output that calls it.)
    if (distribution.spread ())
      reduce_over_ranks (t);
    t.finish ();
    Observables o = t.observables ();
    if (tally)
      *tally = std::move (t);
    // Measured at the last output time (the end, for the summary).
    o.insert (o.end (), sorting.last ().begin (), sorting.last ().end ());
    scene.field->report (o);
    return o;
  }


  void
  Simulator::prepare_output_directory ()
  {
    if (!is_output_rank ())
      {
        mpi_barrier (); // until rank 0 has made the directory
        return;
      }
    // Files of an earlier run in the same place would mix with this one.
    clear_output_after (0, std::numeric_limits<unsigned long>::max ());
    namespace fs = std::filesystem;
    std::error_code error;
    for (const char *stale :
         {"cells.pvd", "cells.h5", "cells.xdmf", "field.pvd", "statistics.csv"})
      fs::remove (fs::path (directory) / stale, error);
    statistics.open (directory + "/statistics.csv");
    if (scene.settings.write_vtk && scene.settings.cells_vtk)
      cells_series.open (directory + "/cells.pvd");
    if (scene.settings.write_vtk && scene.settings.cells_hdf5)
      trajectory.open (directory, scene.population);
    mpi_barrier ();
  }


  // The output rank's part of preparing the directory, for a new run and
  // a restart alike: it exists, holds the resolved parameters, and has
  // none of what a run wrote from frame @p first_frame or after step
  // @p last_step on (frames, checkpoints), nor its failure dump, summary,
  // field samples or the temporary files of a run killed while writing.
  void
  Simulator::clear_output_after (const unsigned int  first_frame,
                                 const unsigned long last_step)
  {
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::path  root (directory);
    fs::create_directories (root / "vtk", error);
    if (error)
      throw RunError ("cannot create output directory '" + directory +
                      "': " + error.message ());
    const auto index_of = [] (const std::string &name) {
      const auto digits = name.find_first_of ("0123456789");
      return digits == std::string::npos
               ? 0UL
               : std::strtoul (name.c_str () + digits, nullptr, 10);
    };
    for (const auto &entry : fs::directory_iterator (root / "vtk"))
      {
        const std::string name = entry.path ().filename ().string ();
        if ((name.rfind ("cells_", 0) == 0 || name.rfind ("field_", 0) == 0) &&
            (entry.path ().extension () == ".tmp" ||
             index_of (name) >= first_frame))
          fs::remove (entry.path (), error);
      }
    for (const auto &entry : fs::directory_iterator (root))
      if (entry.path ().extension () == ".tmp")
        fs::remove (entry.path (), error);
    if (fs::is_directory (root / "checkpoints"))
      for (const auto &entry : fs::directory_iterator (root / "checkpoints"))
        {
          const std::string name = entry.path ().filename ().string ();
          if (entry.path ().extension () == ".tmp" ||
              (name.rfind ("checkpoint_", 0) == 0 &&
               index_of (name) > last_step))
            fs::remove (entry.path (), error);
        }
    fs::remove_all (root / "failure", error);
    fs::remove (root / "summary.json", error);
    fs::remove (root / "field_samples.csv", error);

    std::ostringstream prm;
    print_parameters (scene.schema, &scene.values, ParameterFormat::prm, prm);
    write_file_atomically (directory + "/parameters.prm", prm.str ());
  }


  void
  Simulator::write_output (const double time, const unsigned long step)
  {
    if (!write_files)
      return;
    // Distributed cells stay where they are: the statistics are
    // reductions over the ranks, sorting is measured on the contacts each
    // rank finds, and each rank writes its piece of a frame. Only the HDF5
    // trajectory, which has no per-rank form yet, takes them all onto
    // rank 0 first.
    if (scene.settings.write_vtk && scene.settings.cells_hdf5)
      gather_cells (step, time);
    const bool pieces = distribution.spread ();
    if (sorting.enabled ())
      {
        ScopedTimer timer (timings, sorting_part);
        if (pieces)
          measure_sorting_over_ranks (time);
        // (Gathered, the other ranks hold no cells: rank 0 alone measures.)
        else if (!distributed () || is_output_rank ())
          sorting.measure (scene.population, time, n_outputs);
      }
    ScopedTimer timer (timings, output_part);
    // observe() and the field's output are collective over MPI ranks.
    const bool           lead = is_output_rank ();
    StatisticsTable::Row row{{"time", time}, {"step", double (step)}};
    Tally                tally;
    for (const auto &item : observe (&tally))
      row.push_back (item);

    if (scene.settings.write_vtk)
      {
        std::ostringstream frame;
        frame << "vtk/cells_" << std::setw (5) << std::setfill ('0')
              << n_outputs;
        if (scene.settings.cells_vtk && !pieces)
          {
            if (lead)
              write_cells_vtp (scene.population,
                               directory + "/" + frame.str () + ".vtp",
                               scene.settings.vtk_encoding);
            cells_series.add (time, frame.str () + ".vtp");
          }
        if (scene.settings.cells_vtk && pieces)
          {
            write_cell_pieces (frame.str (), tally);
            cells_series.add (time, frame.str () + ".pvtp");
          }
        if (scene.settings.cells_hdf5 && lead)
          trajectory.write_frame (scene.population, time, n_outputs);

        const std::string field_file =
          scene.field->write_output (directory + "/vtk", n_outputs, time);
        if (!field_file.empty ())
          {
            if (lead && !field_series.opened ())
              field_series.open (directory + "/field.pvd");
            field_series.add (time, "vtk/" + field_file);
          }
      }
    // The row last: a killed run's statistics.csv never runs ahead of its
    // frames (each file is whole up to its last line or frame).
    statistics.add_row (row);
    ++n_outputs;
  }


  // Sorting with distributed cells: each rank finds the contacts of the
  // cells it owns (with the lower id of a pair; its ghosts cover the
  // contact gap), and every rank measures the whole graph from all
  // ranks' contacts, groups and centroids (O(cells), not O(nodes)).
  void
  Simulator::measure_sorting_over_ranks (const double time)
  {
    const Population               &p = scene.population;
    std::vector<ContactGraph::Edge> local;
    sorting.find_contacts (p, local);
    std::vector<double> mine_edges, mine_cells;
    for (const auto &[a, b] : local)
      if (p.owned[a])
        mine_edges.insert (mine_edges.end (),
                           {double (p.id[a]), double (p.id[b])});
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      if (p.owned[c])
        {
          const Vec3 x = p.centroid (c);
          mine_cells.insert (
            mine_cells.end (),
            {double (p.id[c]), double (p.group_of_cell (c)), x[0], x[1], x[2]});
        }
    // (Timed with the sorting measurement.)
    const std::vector<double> all_edges = gather_over_ranks (mine_edges);
    const std::vector<double> all_cells = gather_over_ranks (mine_cells);
    const std::size_t         n_cells   = all_cells.size () / 5;
    std::vector<int>          group (n_cells, -1);
    std::vector<Vec3>         centroids (n_cells, Vec3::Zero ());
    for (std::size_t k = 0; k < n_cells; ++k)
      {
        const auto id = std::size_t (all_cells[5 * k]);
        group[id]     = int (all_cells[5 * k + 1]);
        centroids[id] = Vec3 (all_cells[5 * k + 2],
                              all_cells[5 * k + 3],
                              all_cells[5 * k + 4]);
      }
    std::vector<ContactGraph::Edge> contacts;
    for (std::size_t e = 0; e + 1 < all_edges.size (); e += 2)
      contacts.emplace_back (unsigned (all_edges[e]),
                             unsigned (all_edges[e + 1]));
    std::sort (contacts.begin (), contacts.end ());
    sorting
      .measure (group, centroids, std::move (contacts), p, time, n_outputs);
  }


  // One frame of distributed cells: every rank's owned cells as a piece
  // FRAME_RANK.vtp, then FRAME.pvtp listing them (rank 0, once all are
  // whole, so that a frame is never listed before its pieces exist).
  void
  Simulator::write_cell_pieces (const std::string &frame, const Tally &tally)
  {
    Population &p = scene.population;
    // The aggregates of all ranks' links (a rank's own labels see only
    // the cells it holds).
    if (!p.aggregate.empty ())
      for (unsigned int c = 0; c < p.n_cells (); ++c)
        p.aggregate[c] = tally.component_of ("aggregates", p.id[c]);
    const int  rank = mpi_rank (), size = mpi_ranks ();
    const auto piece = [&frame] (const int r) {
      return frame + "_" + std::to_string (r) + ".vtp";
    };
    write_cells_vtp (p,
                     directory + "/" + piece (rank),
                     scene.settings.vtk_encoding);
    mpi_barrier ();
    if (rank != 0)
      return;
    std::vector<std::string> names;
    for (int r = 0; r < size; ++r)
      names.push_back (std::filesystem::path (piece (r)).filename ().string ());
    write_cells_pvtp (directory + "/" + frame + ".pvtp", names);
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
    summary["field"]             = s.field_name;
    summary["postprocess"]       = s.postprocess;
    summary["cells"]             = total_cells;
    summary["nodes"]             = total_nodes;
    summary["steps"]             = steps;
    summary["time step"]         = s.time_step;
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
    int ranks = 1;
    if (mpi_running ())
      MPI_Comm_size (MPI_COMM_WORLD, &ranks);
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
          !scene.settings.cells_follow_field ? "balanced"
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
        unsigned long sent = scene.field->points_sent ();
        MPI_Allreduce (MPI_IN_PLACE,
                       &sent,
                       1,
                       MPI_UNSIGNED_LONG,
                       MPI_SUM,
                       MPI_COMM_WORLD);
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
    write_file_atomically (directory + "/summary.json",
                           summary.dump (2) + "\n");
  }


  RunStatus
  Simulator::run ()
  {
    const auto           start = Timings::Clock::now ();
    const SceneSettings &s     = scene.settings;
    if (write_files && restart == nullptr)
      {
        ScopedTimer timer (timings, output_part);
        prepare_output_directory ();
      }

    // Steps and outputs on the grid of Scene/Time step, counted in
    // integers (checked on loading); a short last step lands exactly on
    // the end time.
    const double        dt      = s.time_step;
    const unsigned long n_steps = s.n_steps;
    const unsigned long limit =
      max_steps > 0 ? std::min (max_steps, n_steps) : n_steps;
    double        time  = 0;
    unsigned long first = 1;
    if (restart != nullptr)
      {
        // Continue from the checkpoint's step: its state, its sample of
        // the field, the output files cut back to its time.
        unsigned long done = 0;
        {
          ScopedTimer timer (timings, output_part);
          restore_state (*restart, time, done);
        }
        if (write_files)
          {
            ScopedTimer timer (timings, output_part);
            prepare_restart_directory (time, done);
          }
        guard.remember (scene.population, done, time);
        first = done + 1;
      }
    else
      {
        // Distributed cells are spread over the ranks before the first
        // frame, which every rank then writes its piece of.
        if (distributed ())
          {
            ScopedTimer timer (timings, exchange_part);
            if (distribution.update ({&field_sample, &apical_node}))
              cells_changed (0, 0);
          }
        sample_field ();
        guard.remember (scene.population, 0, 0);
        write_output (0, 0);
      }
    last_checkpoint_wall = Timings::Clock::now ();

    ProgressLine               progress (show_progress, s.end_time);
    const InterruptionHandlers handlers;
    unsigned long              step        = first - 1;
    int                        interrupted = 0;
    try
      {
        for (step = first; step <= limit; ++step)
          {
            StepContext context;
            context.time  = time;
            context.step  = step;
            context.dt    = (step == n_steps) ? s.end_time - time : dt;
            context.field = &field_sample;
            // Distributed cells: each rank's cells are brought up to where
            // they are now (after an output, back from rank 0).
            if (distributed ())
              {
                ScopedTimer timer (timings, exchange_part);
                if (distribution.update ({&field_sample, &apical_node}))
                  cells_changed (step - 1, time);
              }
            // Operator splitting: cell step k of n_sub in this field step.
            const unsigned int n_sub = s.cell_steps_per_field_step;
            const unsigned int k     = (step - 1) % n_sub;
            bool               fresh = false;
            if (!s.strang && k == 0)
              {
                // n_sub = 1 keeps the short last step; otherwise the end
                // time is a multiple of dt_field (checked on loading).
                advance_field (time, n_sub == 1 ? context.dt : n_sub * dt);
                fresh = true;
              }
            if (s.strang && k == n_sub / 2)
              {
                advance_field (time - k * dt, n_sub * dt);
                fresh = true;
              }
            if (fresh || s.sample_every_cell_step)
              sample_field ();
            advance_cells (context);
            time = (step == n_steps) ? s.end_time : step * dt;

            // SIGINT/SIGTERM: stop here, at a step boundary, with this
            // step's frame written (all ranks agree on the step).
            if (distributed ())
              {
                // The ranks meet here: what one waits for the others is
                // the cells' imbalance, timed with their exchange.
                ScopedTimer timer (timings, exchange_part);
                interrupted = signal_on_any_rank ();
              }
            else
              interrupted = signal_on_any_rank ();
            const bool last = (step == limit) || interrupted != 0;
            if (last || (s.output_every > 0 && step % s.output_every == 0))
              write_output (time, step);
            // A checkpoint after the frame, so that it counts it; also
            // on an interruption, to go on from there.
            if (checkpoint_due (step) || (interrupted != 0 && write_files))
              write_checkpoint (time, step);
            progress.update (time);
            if (interrupted != 0)
              break;
          }
      }
    catch (const RunError &e)
      {
        // With cells distributed, the rank that failed may be alone in it
        // while the others wait in a collective: it writes what it holds,
        // says why and stops them all.
        if (distributed ())
          {
            const std::string message =
              write_rank_failure (e.what (),
                                  step,
                                  time,
                                  std::chrono::duration<double> (
                                    Timings::Clock::now () - start)
                                    .count ());
            std::cerr << "error (MPI rank " << mpi_rank () << "): " << message
                      << std::endl;
            MPI_Abort (MPI_COMM_WORLD, 1);
          }
        // Whatever stopped the step (a guard, a constraint, a contact),
        // the state that last passed the guard goes to failure/.
        // The first failure is the message; when the disk is full the
        // dump and the summary may fail too, and say so after it.
        std::string message = e.what ();
        if (write_files)
          {
            try
              {
                message += "; the last good state (step " +
                           std::to_string (guard.good_step) + ") is in " +
                           write_failure_dump ();
              }
            catch (const RunError &dump_error)
              {
                message += "; the failure dump could not be written either (" +
                           std::string (dump_error.what ()) + ")";
              }
          }
        progress.finish ();
        try
          {
            write_summary ("failed",
                           message,
                           step,
                           time,
                           std::chrono::duration<double> (
                             Timings::Clock::now () - start)
                             .count ());
          }
        catch (const RunError &summary_error)
          {
            message += "; summary.json could not be written (" +
                       std::string (summary_error.what ()) + ")";
          }
        throw RunError (message);
      }
    progress.finish ();
    if (interrupted != 0)
      {
        std::ostringstream message;
        message << "interrupted by " << signal_name (interrupted)
                << " after step " << step << " of " << n_steps
                << " (t = " << time << " s)";
        write_summary ("interrupted",
                       message.str (),
                       step,
                       time,
                       std::chrono::duration<double> (Timings::Clock::now () -
                                                      start)
                         .count ());
        return RunStatus{RunStatus::interrupted, step, time, interrupted};
      }
    if (limit < n_steps)
      {
        write_summary ("step limit",
                       "stopped after --max-steps " + std::to_string (limit) +
                         " of " + std::to_string (n_steps) + " steps",
                       limit,
                       time,
                       std::chrono::duration<double> (Timings::Clock::now () -
                                                      start)
                         .count ());
        return RunStatus{RunStatus::step_limit, limit, time, 0};
      }
    if (s.field_samples > 0)
      write_field_samples ();
    write_summary (
      "completed",
      "",
      n_steps,
      time,
      std::chrono::duration<double> (Timings::Clock::now () - start).count ());
    return RunStatus{RunStatus::completed, n_steps, time, 0};
  }
} // namespace cello
