// A scene: the validated parameters of a run and everything built from
// them — the population, the effects the scene names, the integrator and
// the field. Loading a scene reads and checks everything (mesh files
// included) and creates nothing on disk, so `cello --check` is a load.
#ifndef CELLO_SCENES_SCENE_H
#define CELLO_SCENES_SCENE_H

#include <cello/base/parameter_schema.h>
#include <cello/base/parameter_values.h>
#include <cello/cells/population.h>
#include <cello/effects/interface.h>
#include <cello/field/interface.h>
#include <cello/integrators/interface.h>
#include <cello/output/vtk_output.h>
#include <cello/scenes/resource_estimate.h>

#include <memory>
#include <string>
#include <vector>

namespace cello
{
  /// Scene/Time step control.
  enum class TimeStepControl
  {
    refuse,
    substep,
    adaptive,
    unchecked
  };

  /// The plain settings of the Scene, Medium, Constraints and Output
  /// sections.
  struct SceneSettings
  {
    std::string name;
    std::string description;
    double      end_time        = 0;
    double      time_step       = 0;
    double      output_interval = 0;
    /// Steps of Time step to End time (the last one may be short), and
    /// between two outputs (0: only the first and the last state); both
    /// checked on loading, so the time loop counts in integers.
    unsigned long            n_steps            = 0;
    unsigned long            output_every       = 0;
    TimeStepControl          time_step_control  = TimeStepControl::refuse;
    double                   stability_fraction = 0.9;
    double                   maximum_node_displacement = 0;
    bool                     step_guards               = true;
    unsigned long            random_seed               = 0;
    std::vector<std::string> effect_names;
    std::string              integrator_name;
    std::string              field_name;
    double                   drag                      = 0;
    bool                     strang                    = false;
    unsigned int             cell_steps_per_field_step = 1;
    bool                     sample_every_cell_step    = false;
    bool                     two_way                   = false;
    double                   secretion_rate            = 0; ///< per cell
    double                   footprint_height          = 0;
    /// Parallel/Cell ownership: distributed cells follow the field's
    /// partition (when it is split over the ranks), else the bisection.
    bool         cells_follow_field    = false;
    double       constraint_tolerance  = 0;
    unsigned int constraint_iterations = 0;
    std::string  output_directory;
    bool         write_vtk    = true;
    VtkEncoding  vtk_encoding = VtkEncoding::compressed;
    /// Output/Format: the cells' frames as .vtp, and/or in cells.h5.
    bool cells_vtk = true, cells_hdf5 = false;
    /// Steps between checkpoints (0: none by simulated time), minutes of
    /// wall time between them (0: none), and how many are kept.
    unsigned long            checkpoint_every        = 0;
    double                   checkpoint_wall_minutes = 0;
    unsigned int             checkpoints_kept        = 2;
    unsigned int             field_samples           = 0;
    std::vector<double>      field_sample_annulus{50, 400};
    std::vector<std::string> postprocess;

    /// The largest number of steps of a run: 2^53, up to which the step
    /// counter and step × Time step are exact in double precision.
    static constexpr unsigned long maximum_steps = 1UL << 53;
  };


  class Scene
  {
  public:
    /**
     * Reads @p prm_file, applies @p overrides ("Section/Entry=value"),
     * validates every entry and builds the scene. Sections of plugins the
     * scene does not name are skipped, each with a line in @p notes.
     * Throws InputError on any bad input.
     *
     * With @p in_blocks_if_distributed, on several MPI ranks whose cells
     * the time loop will distribute (why_cells_replicated() empty), each
     * rank builds only its block of the cells (cells_in_blocks), so that
     * no rank ever holds the whole population; a run from a checkpoint,
     * which restores every cell on every rank, passes false.
     */
    static Scene
    load (const std::string              &prm_file,
          const std::vector<std::string> &overrides,
          std::vector<std::string>       &notes,
          bool                            in_blocks_if_distributed = false);

    /// Why the time loop keeps the cells replicated on every rank (an
    /// effect or the integrator cannot distribute them, or
    /// CELLO_CELLS_OVER_RANKS=replicated), or empty.
    std::string
    why_cells_replicated () const;

    /// Every section cello declares, all plugins included.
    static SectionSpec
    full_schema ();

    /// The explicit stability limit of the named effects, s.
    double
    stable_time_step () const;

    std::string                          prm_file;
    std::vector<std::string>             overrides; ///< the --set list
    SceneSettings                        settings;
    SectionSpec                          schema; ///< this run's sections
    ParameterValues                      values;
    Population                           population;
    std::vector<std::unique_ptr<Effect>> effects;
    std::unique_ptr<Integrator>          integrator;
    std::unique_ptr<Field>               field;
    /// Made before the population and the field's mesh existed.
    ResourceEstimate estimate;
    /// Whether this rank's population is one block of the cells (by id),
    /// not all of them (load()).
    bool cells_in_blocks = false;
  };
} // namespace cello

#endif
