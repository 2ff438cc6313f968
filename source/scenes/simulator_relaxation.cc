// The quasi-static integrator's load step (scenes/simulator.h): relaxed to
// equilibrium on the constraints' manifold, with the forces the
// constraints leave as its residual.
#include <cello/scenes/simulator.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cello
{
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
        message << located (context)
                << ": the static solve did not reach Static/Relative "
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
} // namespace cello
