"""Chapters 2-3: trajectory prediction with one-hidden-layer networks (:ref:`methods-prediction`).

The modules, one concept each:

* :mod:`~uavstudy.prediction.activations`: the activation functions, the base
  class :class:`Activation` to write a new one, and the registry of names;
* :mod:`~uavstudy.prediction.network`: MATLAB ``fitnet`` (processing,
  initialisation, division) and :class:`Network`, which saves and loads;
* :mod:`~uavstudy.prediction.levenberg_marquardt`: MATLAB ``trainlm`` with the
  exact step, fast;
* :mod:`~uavstudy.prediction.metrics`: the paper's five error measures;
* :mod:`~uavstudy.prediction.experiments`: one training (:func:`train_axis`),
  the one cell of every grid (:func:`prediction_cell`) and the grids
  (:func:`run_grid`, :func:`run_grids`), run by :func:`uavstudy.sweep.run_grid`;
* :mod:`~uavstudy.prediction.summaries`: tables over seeds;
* :mod:`~uavstudy.prediction.shape`: shape measures of an activation;
* :mod:`~uavstudy.prediction.ablation_experiments`: chapter 3's comparisons;
* :mod:`~uavstudy.prediction.plots`: the figures;
* :mod:`~uavstudy.prediction.estimator`: :class:`FitnetRegressor`, the network
  as a scikit-learn estimator (its methods need the ``sklearn`` extra).
"""
from .ablation_experiments import ABLATION_PARTS
from .ablation_experiments import CODED_VARIANTS
from .ablation_experiments import ablation_parts
from .ablation_experiments import hyperparameter_settings
from .ablation_experiments import hyperparameter_sweeps
from .ablation_experiments import label_sweeps
from .ablation_experiments import net_input_medians
from .ablation_experiments import noise_free_flight
from .activations import ACTIVATIONS
from .activations import ADAPTOSWELLIGAUSS_VARIANTS
from .activations import PAPER_ACTIVATIONS
from .activations import Activation
from .activations import ActivationLike
from .activations import activation_from_config
from .activations import activation_names
from .activations import get_activation
from .activations import register_activation
from .estimator import FitnetRegressor
from .experiments import CELL_METRICS
from .experiments import CLEAN_TEST
from .experiments import NOISE_COLUMNS
from .experiments import RESULT_COLUMNS
from .experiments import InMemoryTrajectories
from .experiments import TrainedRun
from .experiments import cell_keys
from .experiments import cell_record
from .experiments import linear_baseline
from .experiments import prediction_cell
from .experiments import run_grid
from .experiments import run_grids
from .experiments import tidy_rows
from .experiments import train_axis
from .levenberg_marquardt import STOP_REASONS
from .levenberg_marquardt import TRAINLM_DEFAULTS
from .levenberg_marquardt import TrainingRecord
from .levenberg_marquardt import dense_lm_step
from .levenberg_marquardt import jacobian
from .levenberg_marquardt import lm_step
from .levenberg_marquardt import train_lm
from .levenberg_marquardt import training_memory
from .metrics import METRICS
from .metrics import ZERO_TOLERANCE_M
from .metrics import regression_metrics
from .network import INITS
from .network import INPUT_MODES
from .network import MapMinMax
from .network import Network
from .network import as_prediction_set
from .network import dividerand
from .network import fitnet
from .network import hidden_net_inputs
from .network import nguyen_widrow
from .network import prediction_problem
from .network import removeconstantrows
from .shape import batch_dependence
from .shape import branch_jump
from .shape import derivative_error
from .shape import shape_properties
from .summaries import aggregate_over_seeds
from .summaries import format_summary
from .summaries import noise_table
from .summaries import ranking
from .summaries import summary_table

__all__ = [
    "ABLATION_PARTS",
    "ACTIVATIONS",
    "ADAPTOSWELLIGAUSS_VARIANTS",
    "Activation",
    "ActivationLike",
    "CELL_METRICS",
    "CLEAN_TEST",
    "CODED_VARIANTS",
    "FitnetRegressor",
    "INITS",
    "INPUT_MODES",
    "InMemoryTrajectories",
    "METRICS",
    "MapMinMax",
    "NOISE_COLUMNS",
    "Network",
    "PAPER_ACTIVATIONS",
    "RESULT_COLUMNS",
    "STOP_REASONS",
    "TRAINLM_DEFAULTS",
    "TrainedRun",
    "TrainingRecord",
    "ZERO_TOLERANCE_M",
    "ablation_parts",
    "activation_from_config",
    "activation_names",
    "aggregate_over_seeds",
    "as_prediction_set",
    "batch_dependence",
    "branch_jump",
    "cell_keys",
    "cell_record",
    "dense_lm_step",
    "derivative_error",
    "dividerand",
    "fitnet",
    "format_summary",
    "get_activation",
    "hidden_net_inputs",
    "hyperparameter_settings",
    "hyperparameter_sweeps",
    "jacobian",
    "label_sweeps",
    "linear_baseline",
    "lm_step",
    "net_input_medians",
    "nguyen_widrow",
    "noise_free_flight",
    "noise_table",
    "prediction_cell",
    "prediction_problem",
    "ranking",
    "register_activation",
    "regression_metrics",
    "removeconstantrows",
    "run_grid",
    "run_grids",
    "shape_properties",
    "summary_table",
    "tidy_rows",
    "train_axis",
    "train_lm",
    "training_memory",
]
