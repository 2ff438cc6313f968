#ifndef CELLO_SCENES_STEP_GUARD_H
#define CELLO_SCENES_STEP_GUARD_H

#include <cello/cells/population.h>

#include <string>
#include <vector>

namespace cello
{
  /**
   * The per-step check of the time loop (Scene/Step guards): positions,
   * velocities and forces finite, every facet larger than 1e-6 of its rest
   * area, every cell's volume positive, the sampled field values finite.
   * One pass over nodes and facets that only sets a flag per block of four
   * cells (in parallel where that pays); only a
   * failing step looks for the first culprit and describes it. The guard
   * also keeps a copy of the last state that passed, for the failure dump.
   */
  class StepGuard
  {
  public:
    /// The rest areas come from the population's shapes.
    explicit StepGuard (const Population &population);

    /// Copies positions and velocities as the last good state.
    void
    remember (const Population &population, unsigned long step, double time);

    /**
     * Empty if every force and field value is finite; otherwise which
     * node's is not. Run between the forces and the integration.
     */
    std::string
    check_forces (const Population          &population,
                  const std::vector<double> &field_values) const;

    /**
     * Empty if the state after a step passes (positions and velocities
     * finite, facets, volumes; the forces and field values are
     * check_forces()'s); otherwise what is wrong, naming the cell and the
     * node or facet ("facet 4 (nodes 1, 2, 5) of cell 7 has collapsed …").
     * @p field_values only serve the description.
     */
    std::string
    check (const Population          &population,
           const std::vector<double> &field_values) const;

    /// The facet area ratio below which a facet counts as collapsed.
    static constexpr double collapsed_area_ratio = 1e-6;

    std::vector<Vec3> good_positions;
    std::vector<Vec3> good_velocities;
    unsigned long     good_step = 0;
    double            good_time = 0;

  private:
    std::string
    describe (const Population          &population,
              const std::vector<double> &field_values) const;

    /// Per shape and facet: |(b − a) × (c − a)|² at rest, times the ratio².
    std::vector<std::vector<double>> collapse_threshold;
    /// Scratch of check(): the blocks of four cells of one shape, and
    /// whether each passed.
    mutable std::vector<unsigned int> block_first;
    mutable std::vector<char>         block_sound;
  };
} // namespace cello

#endif
