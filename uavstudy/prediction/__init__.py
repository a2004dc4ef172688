"""Chapters 2-3: trajectory prediction with one-hidden-layer networks (SPEC section 2)."""
from .activations import ACTIVATIONS
from .activations import ADAPTOSWELLIGAUSS_VARIANTS
from .activations import Activation
from .activations import activation_names
from .activations import get_activation
from .experiments import TrainedRun
from .experiments import format_summary
from .experiments import linear_baseline
from .experiments import ranking
from .experiments import run_grid
from .experiments import summary_table
from .experiments import train_axis
from .levenberg_marquardt import STOP_REASONS
from .levenberg_marquardt import TRAINLM_DEFAULTS
from .levenberg_marquardt import TrainingRecord
from .levenberg_marquardt import dense_lm_step
from .levenberg_marquardt import jacobian
from .levenberg_marquardt import lm_step
from .levenberg_marquardt import train_lm
from .metrics import METRICS
from .metrics import regression_metrics
from .network import INPUT_MODES
from .network import MapMinMax
from .network import Network
from .network import dividerand
from .network import fitnet
from .network import nguyen_widrow
from .network import prediction_problem
from .network import removeconstantrows

__all__ = [
    "ACTIVATIONS",
    "ADAPTOSWELLIGAUSS_VARIANTS",
    "Activation",
    "INPUT_MODES",
    "METRICS",
    "MapMinMax",
    "Network",
    "STOP_REASONS",
    "TRAINLM_DEFAULTS",
    "TrainedRun",
    "TrainingRecord",
    "activation_names",
    "dense_lm_step",
    "dividerand",
    "fitnet",
    "format_summary",
    "get_activation",
    "jacobian",
    "linear_baseline",
    "lm_step",
    "nguyen_widrow",
    "prediction_problem",
    "ranking",
    "regression_metrics",
    "removeconstantrows",
    "run_grid",
    "summary_table",
    "train_axis",
    "train_lm",
]
