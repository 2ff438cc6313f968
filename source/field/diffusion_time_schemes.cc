// The diffusion field's time schemes: implicit Euler and Crank–Nicolson
// (the θ-scheme, with Rannacher start-up) and BDF2 (class in diffusion.h).
#include "diffusion.h"

namespace cello
{
  namespace diffusion_field
  {

    void
    Diffusion::advance (const double time, const double dt)
    {
      step_start = time;
      if (crank_nicolson && steps == 0 && rannacher)
        {
          // Rannacher: the first step as two implicit Euler half steps.
          theta_step (0.5 * dt, 1.0);
          theta_step (0.5 * dt, 1.0);
        }
      else if (crank_nicolson)
        theta_step (dt, 0.5);
      else if (bdf2 && steps > 0 && dt == previous_dt)
        bdf2_step (dt);
      else
        theta_step (dt, 1.0);
      ++steps;
      previous_dt  = dt;
      current_time = time + dt;
      ghosted      = solution;
      copy_relevant_values ();
    }


    // (M + θ dt (D K + λ M)) c⁺ = (M − (1−θ) dt (D K + λ M)) c + dt f
    void
    Diffusion::theta_step (const double dt, const double theta)
    {
      prepare_system (1 + theta * dt * chemo.decay,
                      theta * dt * chemo.diffusion);
      auto &rhs = scratch[1], &tmp = scratch[2];
      mass.vmult (rhs, solution);
      rhs *= 1 - (1 - theta) * dt * chemo.decay;
      if (theta < 1)
        {
          stiffness.vmult (tmp, solution);
          rhs.add (-(1 - theta) * dt * chemo.diffusion, tmp);
        }
      rhs.add (dt, source);
      if (secreting)
        rhs.add (dt, secretion);
      solve (rhs);
    }


    // (3/2 M + dt (D K + λ M)) c⁺ = M (2 c − c⁻/2) + dt f
    void
    Diffusion::bdf2_step (const double dt)
    {
      prepare_system (1.5 + dt * chemo.decay, dt * chemo.diffusion);
      auto &combination = scratch[2], &rhs = scratch[1];
      combination = solution;
      combination *= 2.0;
      combination.add (-0.5, previous);
      mass.vmult (rhs, combination);
      rhs.add (dt, source);
      if (secreting)
        rhs.add (dt, secretion);
      solve (rhs);
    }


  } // namespace diffusion_field
} // namespace cello
