"""Chapters 2-3: trajectory prediction with one-hidden-layer networks (:ref:`methods-prediction`).

The modules, one concept each:

* :mod:`~uavstudy.prediction.activation_functions`: the base class
  :class:`Activation` to write a new one, and the paper's standard seven;
* :mod:`~uavstudy.prediction.adaptoswelligauss`: the paper's new activation,
  its parts and the authors' coded variants;
* :mod:`~uavstudy.prediction.activations`: the registry of names (and every
  activation's name);
* :mod:`~uavstudy.prediction.network`: MATLAB ``fitnet`` (processing,
  initialisation, division) and :class:`Network`, which saves and loads;
* :mod:`~uavstudy.prediction.levenberg_marquardt`: MATLAB ``trainlm``, and
  :mod:`~uavstudy.prediction.exact_step` its exact step, fast;
* :mod:`~uavstudy.prediction.metrics`: the paper's five error measures;
* :mod:`~uavstudy.prediction.training`: one training (:func:`train_axis`)
  and the linear baseline on the same split;
* :mod:`~uavstudy.prediction.summaries`: tables over seeds;
* :mod:`~uavstudy.prediction.shape`: shape measures of an activation;
* :mod:`~uavstudy.prediction.ablation_experiments`: what chapter 3 compares;
* :mod:`~uavstudy.prediction.plots` and
  :mod:`~uavstudy.prediction.ablation_plots`: the figures;
* :mod:`~uavstudy.prediction.estimator`: :class:`FitnetRegressor`, the network
  as a scikit-learn estimator (its methods need the ``sklearn`` extra).

The grids of runs that the chapters compare, over seeds, are one layer up, in
:mod:`uavstudy.studies` (:func:`~uavstudy.studies.compare_activations`).
"""
from .ablation_experiments import ABLATION_PARTS
from .ablation_experiments import CODED_VARIANTS
from .ablation_experiments import ablation_parts
from .ablation_experiments import hyperparameter_settings
from .ablation_experiments import label_sweeps
from .ablation_experiments import net_input_medians
from .ablation_experiments import noise_free_flight
from .activations import ADAPTOSWELLIGAUSS_VARIANTS
from .activations import PAPER_ACTIVATIONS
from .activations import Activation
from .activations import ActivationLike
from .activations import activation_from_config
from .activations import activation_names
from .activations import get_activation
from .activations import register_activation
from .estimator import FitnetRegressor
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
from .training import CELL_METRICS
from .training import CLEAN_TEST
from .training import NOISE_COLUMNS
from .training import RESULT_COLUMNS
from .training import TrainedRun
from .training import linear_baseline
from .training import train_axis

__all__ = [
    "ABLATION_PARTS",
    "ADAPTOSWELLIGAUSS_VARIANTS",
    "Activation",
    "ActivationLike",
    "CELL_METRICS",
    "CLEAN_TEST",
    "CODED_VARIANTS",
    "FitnetRegressor",
    "INITS",
    "INPUT_MODES",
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
    "dense_lm_step",
    "derivative_error",
    "dividerand",
    "fitnet",
    "format_summary",
    "get_activation",
    "hidden_net_inputs",
    "hyperparameter_settings",
    "jacobian",
    "label_sweeps",
    "linear_baseline",
    "lm_step",
    "net_input_medians",
    "nguyen_widrow",
    "noise_free_flight",
    "noise_table",
    "prediction_problem",
    "ranking",
    "register_activation",
    "regression_metrics",
    "removeconstantrows",
    "shape_properties",
    "summary_table",
    "train_axis",
    "train_lm",
    "training_memory",
]
