"""The studies the chapters run: grids, seed records, ablations and sweep tasks, over the science.

One floor above the science (:mod:`uavstudy.prediction`, :mod:`uavstudy.icdab`):
what a chapter computes over seeds, laid out as cells of the grid runner
(:mod:`uavstudy.sweep`), so the same code runs on a laptop or a cluster.

* :mod:`~uavstudy.studies.prediction_cells` and :mod:`~uavstudy.studies.prediction_grid`:
  chapters 2 and 3, every (axis, activation, seed) as one cell and one tidy
  table (:func:`compare_activations`);
* :mod:`~uavstudy.studies.ablations`: chapter 3's hyperparameter sweeps;
* :mod:`~uavstudy.studies.grid_record`: chapters 2 and 3's kept record of their
  grids, and when it holds the grids asked for (:func:`record_fits`);
* :mod:`~uavstudy.studies.icdab_seeds`: chapter 4's figures on one swarm as one
  record (:func:`seed_record`), and their distribution over swarms;
  :mod:`~uavstudy.studies.seed_table`: the kept record read back
  (:func:`cached_seed_table`);
* :mod:`~uavstudy.studies.takeoff_cells`: chapter 5's planners on one swarm
  (:func:`takeoff_cell`) and their tidy record (:func:`takeoff_table`);
* :mod:`~uavstudy.studies.plots`: the figures of those distributions;
* :mod:`~uavstudy.studies.tasks`: the sweep tasks ``icdab``, ``icdab_seeds``,
  ``takeoff_planner``, ``swarm_scaling`` and ``train``, registered with the runner when this
  package is imported;
* :mod:`~uavstudy.studies.scale_cells`: chapter 7's ``swarm_scaling`` task, one
  swarm of 250 to 10,000 UAVs under a range rule;
* :mod:`~uavstudy.studies.acceptance_cells`: the ``flown_acceptance`` task, one plan
  flown over many draws of an envelope's air (:func:`acceptance_cell`), its tidy
  record (:func:`acceptance_rows`) and the passing margins (:func:`passing_margins`).
* :mod:`~uavstudy.studies.nonlinear_cells`: chapter 10's ``nonlinear`` and
  ``nonlinear_survey`` tasks, a prediction task that is not linear (beyond the paper).
"""
from ..sweep import add_tasks as _add_tasks
from .ablations import hyperparameter_sweeps
from .acceptance_cells import ACCEPTANCE_COLUMNS
from .acceptance_cells import ACCEPTANCE_DEFAULTS
from .acceptance_cells import acceptance_cell
from .acceptance_cells import acceptance_rows
from .acceptance_cells import acceptance_task
from .acceptance_cells import passing_margins
from .icdab_seeds import PAPER_SAFE_DISTANCES
from .icdab_seeds import SEED_DEFAULTS
from .icdab_seeds import SeedParams
from .icdab_seeds import SeedRecord
from .icdab_seeds import check_seed_params
from .icdab_seeds import distribution
from .icdab_seeds import key
from .icdab_seeds import seed_record
from .icdab_seeds import swarm_record
from .seed_table import cached_seed_table
from .grid_record import grid_spec
from .grid_record import record_fits
from .grid_record import split_record
from .grid_record import write_grid_record
from .prediction_cells import InMemoryTrajectories
from .prediction_cells import cell_keys
from .prediction_cells import cell_record
from .prediction_cells import prediction_cell
from .prediction_cells import tidy_rows
from .prediction_grid import compare_activations
from .prediction_grid import run_grids
from .scale_cells import SCALE_DEFAULTS
from .scale_cells import SCALE_STRATEGIES
from .scale_cells import scale_cell
from .scale_cells import scale_tasks
from .takeoff_cells import CHAPTER4_STRATEGIES
from .takeoff_cells import RECORD_COLUMNS
from .takeoff_cells import TAKEOFF_DEFAULTS
from .takeoff_cells import chapter4_rows
from .takeoff_cells import check_takeoff_params
from .takeoff_cells import strategy_key
from .takeoff_cells import takeoff_cell
from .takeoff_cells import takeoff_table
from .nonlinear_cells import choose_duration
from .nonlinear_cells import nonlinear_comparison
from .nonlinear_cells import nonlinear_tasks
from .nonlinear_cells import nonlinearity_survey
from .tasks import icdab_record
from .tasks import study_tasks
from .tasks import train_record

__all__ = [
    "ACCEPTANCE_COLUMNS",
    "ACCEPTANCE_DEFAULTS",
    "CHAPTER4_STRATEGIES",
    "InMemoryTrajectories",
    "PAPER_SAFE_DISTANCES",
    "RECORD_COLUMNS",
    "SCALE_DEFAULTS",
    "SCALE_STRATEGIES",
    "SEED_DEFAULTS",
    "TAKEOFF_DEFAULTS",
    "SeedParams",
    "SeedRecord",
    "acceptance_cell",
    "acceptance_rows",
    "acceptance_task",
    "cached_seed_table",
    "cell_keys",
    "cell_record",
    "chapter4_rows",
    "check_seed_params",
    "check_takeoff_params",
    "choose_duration",
    "compare_activations",
    "distribution",
    "grid_spec",
    "hyperparameter_sweeps",
    "icdab_record",
    "key",
    "nonlinear_comparison",
    "nonlinear_tasks",
    "nonlinearity_survey",
    "passing_margins",
    "record_fits",
    "prediction_cell",
    "run_grids",
    "scale_cell",
    "scale_tasks",
    "seed_record",
    "split_record",
    "strategy_key",
    "study_tasks",
    "swarm_record",
    "takeoff_cell",
    "takeoff_table",
    "tidy_rows",
    "train_record",
    "write_grid_record",
]

# the hook: the study's tasks join the runner's registry (the runner imports nothing up here)
# scale_tasks: chapter 7's swarm_scaling; acceptance_task: the flown acceptance test;
# nonlinear_tasks: chapter 10's nonlinear and nonlinear_survey
_add_tasks(study_tasks() + scale_tasks() + (acceptance_task(),) + nonlinear_tasks())
