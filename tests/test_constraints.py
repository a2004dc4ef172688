"""The constraints file is the record's environment: every package the study's book and
test extras need, pinned, each pin inside the range pyproject.toml allows."""
import re
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
EXTRAS = ("book", "test")


def canonical(name):
    return re.sub(r"[-_.]+", "-", name).lower()


def pins():
    found = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, sep, version = line.partition("==")
            assert sep, f"not a pin: {line!r}"
            found[canonical(name)] = Version(version.strip())
    return found


def direct_requirements():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in EXTRAS:
        reqs += project["optional-dependencies"][extra]
    return [Requirement(r) for r in reqs]


def test_every_direct_requirement_is_pinned_inside_its_range():
    pinned = pins()
    for req in direct_requirements():
        key = canonical(req.name)
        assert key in pinned, f"{req.name} is not in constraints.txt"
        assert req.specifier.contains(pinned[key], prereleases=True), (
            f"{req.name}=={pinned[key]} is outside pyproject's {req.specifier}")


def test_every_package_the_extras_pull_in_is_pinned():
    pinned, seen = pins(), set()
    todo = [(r, ("",)) for r in direct_requirements()]
    while todo:
        req, extras = todo.pop()
        key = canonical(req.name)
        if key in seen:
            continue
        seen.add(key)
        assert key in pinned, f"{req.name} (needed by the {EXTRAS} extras) is not pinned"
        try:
            needs = metadata.requires(req.name) or []
        except metadata.PackageNotFoundError:
            pytest.fail(f"{req.name} is pinned but not installed here")
        for text in needs:
            sub = Requirement(text)
            wanted = tuple(req.extras) or ("",)
            if sub.marker is None or any(sub.marker.evaluate({"extra": e}) for e in wanted):
                todo.append((sub, tuple(sub.extras)))
    assert {"numpy", "numba", "jupyter-book", "nbval"} <= seen


def test_the_readme_and_ci_install_with_it():
    command = "-c constraints.txt -e '.[book,test]'"
    assert command in (ROOT / "README.md").read_text()
    assert command in (ROOT / ".ci" / "run").read_text()
