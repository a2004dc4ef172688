"""Chapters 2-3: trajectory prediction with one-hidden-layer networks (SPEC section 2)."""
from .activations import ACTIVATIONS
from .activations import ADAPTOSWELLIGAUSS_VARIANTS
from .activations import Activation
from .activations import activation_names
from .activations import get_activation
from .levenberg_marquardt import STOP_REASONS
from .levenberg_marquardt import TRAINLM_DEFAULTS
from .levenberg_marquardt import TrainingRecord
from .levenberg_marquardt import dense_lm_step
from .levenberg_marquardt import jacobian
from .levenberg_marquardt import lm_step
from .levenberg_marquardt import train_lm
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
    "MapMinMax",
    "Network",
    "STOP_REASONS",
    "TRAINLM_DEFAULTS",
    "TrainingRecord",
    "activation_names",
    "dense_lm_step",
    "dividerand",
    "fitnet",
    "get_activation",
    "jacobian",
    "lm_step",
    "nguyen_widrow",
    "prediction_problem",
    "removeconstantrows",
    "train_lm",
]
