"""glibc's malloc on Dask's workers: the study's LocalCluster, the plugin, the book's command.

Dask's nanny starts each worker with ``MALLOC_TRIM_THRESHOLD_=65536``, which
pins glibc's mmap threshold at 128 KiB. The references here are the kernel's
count of minor page faults (``resource.getrusage``) and its page size: a
1 MiB buffer that is a fresh ``mmap`` each time costs one fault per page, one
reused from the heap costs none. No timing is asserted.
"""
from __future__ import annotations

import json
import os
import resource
import shlex
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from uavstudy import InputError
from uavstudy.sweep import executors as ex

distributed = pytest.importorskip("distributed")
dask = pytest.importorskip("dask")
cloudpickle = pytest.importorskip("cloudpickle")
# this module's functions travel to the workers by value (a worker cannot import tests/)
cloudpickle.register_pickle_by_value(sys.modules[__name__])

REPO = Path(__file__).resolve().parents[1]
BOOK = REPO / "book" / "cluster.md"
TRIM = ex.TRIM_VARIABLE
PRE_SPAWN = "distributed.nanny.pre-spawn-environ"
glibc_only = pytest.mark.skipif(ex._glibc() is None, reason="the C library is not glibc")

# allocate, touch and free a 1 MiB buffer 200 times; print the minor faults it cost
CHURN = textwrap.dedent("""
    import resource
    import numpy as np

    def churn():
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        for _ in range(200):
            np.ones(2**17)  # 1 MiB of float64, written and freed
        return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
""")
BUFFER_PAGES = 2**20 // resource.getpagesize()


def churn_faults():
    """The CHURN loop's minor faults in the calling process."""
    scope: dict = {}
    exec(CHURN, scope)  # noqa: S102 - the loop above, one definition for every process
    return scope["churn"]()


@pytest.fixture
def environ_kept():
    """``os.environ`` restored after the test, whatever a plain LocalCluster wrote into it."""
    saved = dict(os.environ)
    yield saved  # as the test found it
    os.environ.clear()
    os.environ.update(saved)


def environ_at_start(name: str):
    """``name`` in the environment this process started with (what glibc read), or None."""
    import os

    try:
        with open("/proc/self/environ", "rb") as fh:
            start = dict(item.split(b"=", 1) for item in fh.read().split(b"\0") if b"=" in item)
    except OSError:  # not Linux: the environment as it is now
        return os.environ.get(name)
    value = start.get(name.encode())
    return None if value is None else value.decode()


def worker_plugins(dask_worker) -> list:
    return sorted(dask_worker.plugins)


def worker_environ(client, name: str) -> list:
    """``name`` in each worker's starting environment (run there, not read here)."""
    return sorted(client.run(environ_at_start, name).values(), key=str)


# --- the study's LocalCluster ---------------------------------------------------------------
@pytest.mark.slow
def test_the_study_cluster_has_no_trim_variable_and_leaves_the_caller_as_it_was(environ_kept):
    caller, logged = dict(os.environ), []
    with dask.config.set({f"{PRE_SPAWN}.{TRIM}": 12345}):  # the caller's own setting
        for _ in range(2):  # a second cluster from the same process is clean too
            with ex.dask_client("local", workers=2, log=logged.append) as client:
                assert worker_environ(client, TRIM) == [None, None]
                # the rest of the nanny's pre-spawn environment is kept
                assert worker_environ(client, "OMP_NUM_THREADS") == ["1", "1"]
                assert all(ex.MallocThresholds.name in names
                           for names in client.run(worker_plugins).values())
            assert dict(os.environ) == caller
            assert dask.config.get(f"{PRE_SPAWN}.{TRIM}") == 12345
    assert len(logged) == 2 and all("2 workers" in line for line in logged)


@pytest.mark.slow
def test_a_plain_cluster_leaves_the_variable_behind_and_the_study_cluster_ignores_it(
        environ_kept):
    os.environ.pop(TRIM, None)  # whatever the shell had (the fixture puts it back)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as plain, \
            distributed.Client(plain) as client:
        assert worker_environ(client, TRIM) == ["65536"]
    # Dask's own cluster wrote its pre-spawn variables into this process
    assert os.environ.get(TRIM) == "65536"
    polluted = dict(os.environ)
    with ex.dask_client("local", workers=1, log=lambda line: None) as client:
        assert worker_environ(client, TRIM) == [None]
    assert dict(os.environ) == polluted


# --- raise_malloc_thresholds and the plugin ---------------------------------------------------
@glibc_only
@pytest.mark.parametrize("variable", [None, "65536"])
def test_mallopt_ends_the_page_faults_of_a_pinned_threshold(variable):
    code = CHURN + textwrap.dedent("""
        from uavstudy.sweep.executors import raise_malloc_thresholds

        churn()  # the heap settles
        before = churn()
        took = raise_malloc_thresholds()
        churn()
        print(before, took, churn())
    """)
    env = {k: v for k, v in os.environ.items() if k != TRIM}
    if variable is not None:
        env[TRIM] = variable
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, timeout=120, check=True)
    before, took, after = out.stdout.split()
    assert took == "True"
    if variable is None:  # glibc's adaptive threshold: the buffer is reused from the start
        assert int(before) < 200 * BUFFER_PAGES / 20
    else:  # pinned: each of the 200 buffers is a fresh mmap, one fault per page
        assert int(before) >= 200 * BUFFER_PAGES * 0.9
    assert int(after) < 200 * BUFFER_PAGES / 20


def test_off_glibc_the_setting_is_a_no_op_with_a_warning(monkeypatch):
    monkeypatch.setattr(ex, "_glibc", lambda: None)
    with pytest.warns(RuntimeWarning, match="not glibc"):
        assert ex.raise_malloc_thresholds() is False
    with pytest.warns(RuntimeWarning, match="not glibc"):
        ex.MallocThresholds().setup(worker=None)


def test_thresholds_out_of_range_are_one_line_errors():
    with pytest.raises(InputError, match=r"mmap_threshold must be an integer in \[0, 33554432\]"):
        ex.raise_malloc_thresholds(mmap_threshold=2**30)
    with pytest.raises(InputError, match="trim_threshold must be an integer >= 0"):
        ex.MallocThresholds(trim_threshold=-1)


def test_the_plugin_class_loads_dask_only_when_asked_for():
    code = ("import sys; from uavstudy.sweep import executors as ex; "
            "a = 'distributed' in sys.modules; p = ex.MallocThresholds; "
            "import pickle; q = pickle.loads(pickle.dumps(p(1024, 2048))); "
            "print(a, 'distributed' in sys.modules, type(q) is p, q.trim_threshold)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    assert out.stdout.split() == ["False", "True", "True", "2048"]


def icdab_cell_faults(seed: int) -> tuple:
    """A 500-UAV ICDAB cell run on a worker: its record and the minor faults it cost there."""
    import resource

    from uavstudy.sweep import get_task

    task = get_task("icdab")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    record = task.function(task.check({}), seed)
    return record, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before


@glibc_only
@pytest.mark.slow
def test_the_plugin_brings_the_page_faults_of_a_cell_down_on_a_default_cluster(environ_kept):
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert worker_environ(client, TRIM) == ["65536"]  # Dask's default, pinned

        def cell(seed):
            return client.submit(icdab_cell_faults, seed, pure=False).result()

        cell(0)  # imports and first allocations
        pinned = [cell(1) for _ in range(2)]
        replies = client.register_plugin(ex.MallocThresholds())
        assert [r["status"] for r in replies.values()] == ["OK"]
        raised = [cell(1) for _ in range(2)]
    # the compiled detection makes few large temporaries, so the cell's faults fall by about
    # five times (from near 100k), no longer by a hundred
    worst_pinned = min(faults for _, faults in pinned)
    assert all(faults < worst_pinned / 3 for _, faults in raised), (
        [f for _, f in pinned], [f for _, f in raised])
    assert pinned[0][0] == raised[0][0]  # speed only: the same record


# --- the book's worker command ----------------------------------------------------------------
def book_worker_command() -> tuple:
    """The environment and argv of the book's ``dask worker`` line that sets a variable."""
    text = BOOK.read_text().replace("\\\n", " ")
    lines = [" ".join(line.split()) for line in text.splitlines()
             if line.startswith("DASK_") and " dask worker " in line]
    assert len(lines) == 1, lines
    words = shlex.split(lines[0])
    n = next(i for i, w in enumerate(words) if w == "dask")
    env = dict(w.split("=", 1) for w in words[:n])
    return env, words[n:]


def book_yaml() -> str:
    """The book's Dask configuration file that sets the nanny's pre-spawn environment."""
    blocks = BOOK.read_text().split("```yaml\n")[1:]
    found = [b.split("```", 1)[0] for b in blocks if "pre-spawn-environ" in b]
    assert len(found) == 1, found
    return found[0]


def nanny_variables(env: dict) -> list:
    """The names the nanny would set before starting a worker, in a process with ``env``."""
    code = ("import json; from distributed.nanny import _get_env_variables; "
            f"print(json.dumps(sorted(_get_env_variables({PRE_SPAWN!r}))))")
    base = {k: v for k, v in os.environ.items() if k not in (TRIM, "DASK_CONFIG")}
    out = subprocess.run([sys.executable, "-c", code], env={**base, **env},
                         capture_output=True, text=True, timeout=120, check=True)
    return json.loads(out.stdout)


def test_the_books_command_and_file_remove_the_variable_from_dask_config(tmp_path):
    assert TRIM in nanny_variables({})  # Dask's default, as a reference
    env, argv = book_worker_command()
    assert argv[:2] == ["dask", "worker"]
    names = nanny_variables(env)
    assert TRIM not in names and "OMP_NUM_THREADS" in names
    (tmp_path / "uavstudy.yaml").write_text(book_yaml())
    assert nanny_variables({"DASK_CONFIG": str(tmp_path)}) == names


@glibc_only
@pytest.mark.slow
def test_a_worker_started_with_the_book_command_keeps_glibcs_thresholds(tmp_path,
                                                                         environ_kept):
    env, argv = book_worker_command()
    dask_exe = str(Path(sys.executable).with_name("dask"))
    with distributed.LocalCluster(n_workers=0, processes=True, dashboard_address=None,
                                  scheduler_port=0) as scheduler, \
            distributed.Client(scheduler) as client:
        argv = [dask_exe, "worker", scheduler.scheduler_address,
                *[w for w in argv[2:] if not w.startswith("tcp://")],
                "--no-dashboard", "--local-directory", str(tmp_path)]
        base = {k: v for k, v in os.environ.items() if k != TRIM}
        with open(tmp_path / "worker.log", "wb") as log:
            worker = subprocess.Popen(argv, env={**base, **env}, stdout=log,
                                      stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        try:
            client.wait_for_workers(1, timeout=90)
            assert worker_environ(client, TRIM) == [None]
            client.run(churn_faults)
            faults, = client.run(churn_faults).values()
        finally:
            worker.terminate()
            worker.wait(timeout=30)
    assert faults < 200 * BUFFER_PAGES / 20, (tmp_path / "worker.log").read_text()[-2000:]

