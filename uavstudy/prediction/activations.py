"""The activations by name: the registry of every activation the study trains.

Paper, sections 3.1 and 3.2; :ref:`methods-prediction-activations`. The
functions themselves are in :mod:`uavstudy.prediction.activation_functions`
(the base class :class:`Activation` and the standard seven) and
:mod:`uavstudy.prediction.adaptoswelligauss` (the paper's new one, its parts
and the authors' coded variants); this module holds their names, and all their
names too:

* the paper's eight (:data:`PAPER_ACTIVATIONS`, the order of Tables 5-7);
* the parts of AdaptoSwelliGauss for the ablation of chapter 3:
  :class:`ElliottGauss` (its upper branch alone) and
  :class:`ContinuousAdaptoSwelliGauss` (the study's continuous variant);
* the authors' coded variants of AdaptoSwelliGauss
  (:data:`ADAPTOSWELLIGAUSS_VARIANTS`).

:func:`register_activation` makes a new one known by name, to
:func:`get_activation`, the grids and the command line; how to write one is
told in :mod:`uavstudy.prediction.activation_functions`.
"""
from __future__ import annotations

import functools
import re
from typing import Any, Callable, Mapping, Union

from .._checks import InputError
from .activation_functions import (PAPER_ACTIVATIONS, RESERVED_NAMES, Activation,
                                   Elliott, LeakyReLU, Maxout, ReLU, Sigmoid, Swish, Tanh)
from .adaptoswelligauss import (ADAPTOSWELLIGAUSS_VARIANTS, AdaptoSwelliGauss,
                                ContinuousAdaptoSwelliGauss, ElliottGauss)

__all__ = [
    "ADAPTOSWELLIGAUSS_VARIANTS",
    "PAPER_ACTIVATIONS",
    "Activation",
    "ActivationLike",
    "AdaptoSwelliGauss",
    "ContinuousAdaptoSwelliGauss",
    "Elliott",
    "ElliottGauss",
    "LeakyReLU",
    "Maxout",
    "ReLU",
    "Sigmoid",
    "Swish",
    "Tanh",
    "activation_from_config",
    "activation_names",
    "get_activation",
    "register_activation",
]

# --- the registry -----------------------------------------------------------------------------
#: An activation as the API accepts it: a registered name, an instance, or a subclass.
ActivationLike = Union[str, Activation, type]

# name -> a class, an instance, or a factory (the named variants)
_REGISTRY: dict = {}
# an activation's own name (Activation.name) -> its class, to rebuild one from its config()
_CLASSES: dict = {}


def _same_definition(old: Any, new: Any) -> bool:
    # Re-running a notebook cell defines the class again: same module and name, a new object.
    if isinstance(old, type) and isinstance(new, type):
        return (old.__module__, old.__qualname__) == (new.__module__, new.__qualname__)
    if isinstance(old, Activation) and isinstance(new, Activation):
        return _same_definition(type(old), type(new)) and old.config() == new.config()
    return False


def _check_methods(cls: type[Activation]) -> None:
    own_forward = cls.forward is not Activation.forward
    missing = [m for m in ("__call__", "derivative") if getattr(cls, m) is getattr(Activation, m)]
    if missing and not own_forward:
        raise InputError(f"activation class {cls.__name__} must define {' and '.join(missing)}"
                         "(x); see help(uavstudy.prediction.Activation)")


def register_activation(name: str, activation: Any = None, *, replace: bool = False) -> Any:
    """Make an activation known by ``name`` to :func:`get_activation`, the grids and the CLI.

    Parameters
    ----------
    name : str
        A new name: letters, digits and underscores, starting with a letter
        (``'linear'`` is the baseline's label and cannot be taken).
    activation : Activation subclass or instance, optional
        A class is instantiated with the keyword arguments given to
        :func:`get_activation`; an instance is returned as it is. Without it,
        ``register_activation(name)`` is a class decorator.
    replace : bool
        Replace an activation already registered under ``name``. Registering
        the same definition again (a notebook cell run twice) needs no
        ``replace``.

    Returns
    -------
    The activation registered (so that the decorator form returns the class).

    Examples
    --------
    >>> class Softsign(Activation):
    ...     def __call__(self, x):
    ...         return x / (1 + abs(x))
    ...     def derivative(self, x):
    ...         return 1 / (1 + abs(x)) ** 2
    >>> _ = register_activation("softsign", Softsign)
    >>> get_activation("softsign")
    Softsign()
    >>> register_activation("tanh", Softsign)
    Traceback (most recent call last):
    ...
    uavstudy._checks.InputError: activation 'tanh' is already registered; pass replace=True to \
replace it
    """
    if activation is None:
        return functools.partial(register_activation, name, replace=replace)
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
        raise InputError(f"an activation name must be letters, digits and underscores, starting "
                         f"with a letter, got {name!r}")
    if name in RESERVED_NAMES:
        raise InputError(f"{name!r} is the label of the least-squares baseline; choose another "
                         "activation name")
    if isinstance(activation, type) and issubclass(activation, Activation):
        cls = activation
    elif isinstance(activation, Activation):
        cls = type(activation)
    else:
        raise InputError(f"register_activation needs an Activation subclass or instance, got "
                         f"{type(activation).__name__}")
    _check_methods(cls)
    old = _REGISTRY.get(name)
    if old is not None and not replace and not _same_definition(old, activation):
        raise InputError(f"activation {name!r} is already registered; pass replace=True to "
                         "replace it")
    _REGISTRY[name] = activation
    _CLASSES[cls.name] = cls
    return activation


def activation_names() -> tuple:
    """Every registered name: the paper's eight, the coded variants, the parts, then yours.

    Examples
    --------
    >>> activation_names()[:3]
    ('sigmoid', 'tanh', 'relu')
    """
    return tuple(_REGISTRY)


def get_activation(name: ActivationLike, **hyperparameters: Any) -> Activation:
    """The activation called ``name``, with optional hyperparameters.

    Parameters
    ----------
    name : str, Activation or Activation subclass
        A name of :func:`activation_names`; an instance is returned as it is;
        a subclass is instantiated.
    **hyperparameters
        Keyword arguments of the activation's class (e.g. ``beta`` for swish).

    Returns
    -------
    Activation

    Examples
    --------
    >>> get_activation("swish", beta=1.0)
    Swish(beta=1.0)
    >>> get_activation("adaptoswelligauss_as_coded").elementwise
    False
    """
    if isinstance(name, Activation):
        if hyperparameters:
            raise InputError("hyperparameters apply only to an activation given by name or class")
        _check_methods(type(name))
        return name
    if isinstance(name, type) and issubclass(name, Activation):
        _check_methods(name)
        return _instantiate(name, name.__name__, hyperparameters)
    if not isinstance(name, str):
        raise InputError(f"activation must be a registered name or an Activation instance, got "
                         f"{type(name).__name__}")
    entry = _REGISTRY.get(name)
    if entry is None:
        raise InputError(f"unknown activation {name!r}; valid: {', '.join(_REGISTRY)} "
                         "(or register_activation)")
    if isinstance(entry, Activation):
        if hyperparameters:
            raise InputError(f"activation {name!r} was registered as an instance; hyperparameters "
                             "apply only to an activation registered as a class")
        return entry
    return _instantiate(entry, name, hyperparameters)


def _instantiate(factory: Callable[..., Activation], name: str,
                 hyperparameters: Mapping[str, Any]) -> Activation:
    try:
        return factory(**hyperparameters)
    except TypeError as exc:
        detail = str(exc).splitlines()[0] if str(exc) else "bad arguments"
        raise InputError(f"cannot make activation {name!r} with hyperparameter(s) "
                         f"{', '.join(sorted(hyperparameters)) or '(none)'}: {detail}") from None


def activation_from_config(config: Mapping[str, Any]) -> Activation:
    """The activation a :meth:`Activation.config` record describes (e.g. read from a file).

    Its class must be registered (under any name) in this session.

    Examples
    --------
    >>> activation_from_config({"name": "swish", "beta": 1.0})
    Swish(beta=1.0)
    """
    if not isinstance(config, Mapping) or not isinstance(config.get("name"), str):
        raise InputError(f"an activation config must be a dict with a 'name', got {config!r}")
    params = {k: v for k, v in config.items() if k != "name"}
    cls = _CLASSES.get(config["name"])
    if cls is None:
        raise InputError(f"activation {config['name']!r} is not registered in this session; "
                         f"define its class and call register_activation({config['name']!r}, ...)")
    return _instantiate(cls, config["name"], params)


def _register_built_ins() -> None:
    paper: tuple[type[Activation], ...] = (Sigmoid, Tanh, ReLU, LeakyReLU, Swish, Maxout, Elliott,
                                           AdaptoSwelliGauss)
    for cls in paper:
        register_activation(cls.name, cls)
    for name, options in ADAPTOSWELLIGAUSS_VARIANTS.items():
        if options:  # the authors' coded variants: AdaptoSwelliGauss with options
            _REGISTRY[name] = functools.partial(AdaptoSwelliGauss, **options)
    for cls in (ElliottGauss, ContinuousAdaptoSwelliGauss):
        register_activation(cls.name, cls)


_register_built_ins()
