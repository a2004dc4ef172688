"""The top-level package: lazy public names, complete __all__ and dir(), light command line."""
import importlib
import subprocess
import sys

import pytest

import uavstudy

HEAVY = ("numpy", "pandas", "scipy", "matplotlib")
# names that the prediction wing's API adds (issue 11); they resolve once it has landed
PREDICTION_API = {"PAPER_ACTIVATIONS", "register_activation", "FitnetRegressor"}


def _modules_after(code: str) -> set:
    code += "\nimport sys\nprint(' '.join(sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    return set(out.split())


def test_importing_the_package_and_its_command_line_imports_no_science():
    loaded = _modules_after("import uavstudy\nimport uavstudy.cli")
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_the_data_and_icdab_commands_register_without_the_science():
    code = ("import argparse\nfrom uavstudy.cli import Parser, data, icdab\n"
            "sub = Parser(prog='u').add_subparsers()\ndata.register(sub)\nicdab.register(sub)")
    loaded = _modules_after(code)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not {m for m in loaded if m.startswith(("uavstudy.data", "uavstudy.icdab"))}


@pytest.mark.parametrize("name", uavstudy.__all__)
def test_every_public_name_resolves_from_its_wing(name):
    if name == "__version__":
        assert isinstance(uavstudy.__version__, str) and uavstudy.__version__
        return
    module = importlib.import_module(uavstudy._EXPORTS[name])
    if name in PREDICTION_API and not hasattr(module, name):
        pytest.xfail(f"{name} arrives with the prediction API of issue 11")
    obj = getattr(uavstudy, name)
    assert obj is getattr(module, name)
    namespace = {}
    exec(f"from uavstudy import {name}", namespace)
    assert namespace[name] is obj


def test_all_and_dir_are_complete():
    assert uavstudy.__all__ == sorted(set(uavstudy.__all__))
    listed = set(dir(uavstudy))
    assert set(uavstudy.__all__) <= listed and {"data", "icdab", "prediction"} <= listed
    for wing, names in (("uavstudy.icdab", ("run_icdab", "Padding", "register_padding",
                                             "Direction", "register_direction")),
                        ("uavstudy.data", ("generate_swarm", "as_trajectories"))):
        for n in names:
            assert n in uavstudy.__all__ and n in importlib.import_module(wing).__all__


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        uavstudy.nothing_here  # noqa: B018
    assert uavstudy.icdab is importlib.import_module("uavstudy.icdab")


def test_every_subpackage_is_an_attribute_of_the_package():
    # `import uavstudy; uavstudy.takeoff` works like the other wings
    import pkgutil

    for info in pkgutil.iter_modules(uavstudy.__path__):
        if not info.name.startswith("_"):
            assert getattr(uavstudy, info.name) is importlib.import_module(
                f"uavstudy.{info.name}"), info.name
