// One mechanics step of the population and the step of Scene/Time step it
// is part of (scenes/simulator.h): forces, the unconstrained advance, the
// constraints as imposed displacements and the velocities they imply,
// sub-steps under the stability limit.
#include <cello/base/mpi.h>
#include <cello/base/threads.h>
#include <cello/scenes/simulator.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cello
{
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
    if (scene.settings.time.step_guards)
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
    if (scene.settings.time.step_guards)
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
        residual = largest_over_ranks (residual);
        ++iteration;
    } while (residual > scene.settings.constraints.tolerance &&
             iteration < scene.settings.constraints.iterations);
    constraint_passes += iteration;
    ++constrained_steps;
    if (residual > scene.settings.constraints.tolerance)
      {
        std::ostringstream message;
        message << located (context) << ": the constraints did not converge in "
                << iteration << " iterations (residual " << residual << " of '"
                << worst->name << "'"
                << (worst->worst_place ().empty ()
                      ? std::string ()
                      : " at " + worst->worst_place ())
                << ", tolerance " << scene.settings.constraints.tolerance
                << "); shorten Scene/Time step or raise "
                   "Constraints/Maximum iterations";
        throw RunError (message.str ());
      }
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
    if (s.time.time_step_control == TimeStepControl::substep ||
        s.time.time_step_control == TimeStepControl::adaptive)
      {
        if (s.time.time_step_control == TimeStepControl::adaptive ||
            stability_limit == 0)
          {
            ScopedTimer timer (timings, stability_part);
            stability_limit = stable_time_step ();
          }
        m = static_cast<unsigned long> (std::ceil (
          context.dt / (s.time.stability_fraction * stability_limit) - 1e-12));
        if (s.time.time_step_control == TimeStepControl::adaptive &&
            s.time.maximum_node_displacement > 0)
          {
            double fastest = 0;
            for (const Vec3 &v : scene.population.velocities)
              fastest = std::max (fastest, v.squaredNorm ());
            fastest = largest_over_ranks (fastest);
            m       = std::max<unsigned long> (m,
                                         static_cast<unsigned long> (std::ceil (
                                           std::sqrt (fastest) * context.dt /
                                             s.time.maximum_node_displacement -
                                           1e-12)));
          }
        m = std::max<unsigned long> (m, 1);
        if (m > maximum_substeps_allowed)
          {
            std::ostringstream message;
            message << located (context) << " would need " << m
                    << " sub-steps (stability limit " << stability_limit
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
    reduce_over_ranks (bounds, Reduction::max);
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
  Simulator::largest_over_ranks (const double value) const
  {
    return distributed () ? max_over_ranks (value) : value;
  }
} // namespace cello
