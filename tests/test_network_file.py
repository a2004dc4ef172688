"""Network.save / Network.load: bit-exact predictions, the processing and metadata kept, the same
bytes for the same network, atomic writes, and one line for a corrupt or foreign file."""
import json
import zipfile

import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.prediction import (Activation, Network, fitnet, get_activation, prediction_problem,
                                 register_activation, train_axis)
from uavstudy.prediction.network_file import FORMAT_VERSION


class ScaledSoftsign(Activation):
    def __init__(self, a=1.0):
        self.a = a

    def __call__(self, x):
        return x / (self.a + np.abs(x))

    def derivative(self, x):
        return self.a / (self.a + np.abs(x)) ** 2


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(40, seed=2)


@pytest.mark.parametrize("axis, activation", [("x", "tanh"), ("z", "maxout"),
                                              ("y", "adaptoswelligauss_as_coded"),
                                              ("z", "adaptoswelligauss_continuous"),
                                              ("x", "leaky_relu")])
def test_round_trip_is_bit_exact(tmp_path, swarm, axis, activation):
    run = train_axis(swarm, axis, activation, seed=1, hidden=4, epochs=10)
    path = run.network.save(tmp_path / "net.npz")
    back = Network.load(path)
    x, _ = prediction_problem(swarm, axis)
    np.testing.assert_array_equal(back.predict(x), run.network.predict(x))
    np.testing.assert_array_equal(back.parameters(), run.network.parameters())
    for name in ("input_keep", "output_keep", "output_constants"):
        np.testing.assert_array_equal(getattr(back, name), getattr(run.network, name))
    for name in ("input_scaling", "output_scaling"):
        a, b = getattr(back, name), getattr(run.network, name)
        np.testing.assert_array_equal(a.xmin, b.xmin)
        np.testing.assert_array_equal(a.xmax, b.xmax)
        assert (a.ymin, a.ymax) == (b.ymin, b.ymax)
    assert back.activation == run.network.activation
    assert back.metadata == run.network.metadata
    assert back.metadata["seed"] == 1 and back.metadata["axis"] == axis
    assert back.metadata["epochs"] == run.record.epochs
    assert back.metadata["stop_reason"] == run.record.stop_reason
    if axis == "z":  # take-off is a constant output row: removed, and restored as 0
        assert 0 not in back.output_keep and np.all(back.predict(x)[:, 0] == 0.0)


def test_the_file_records_what_made_the_network(tmp_path, swarm):
    run = train_axis(swarm, "x", "swish", seed=3, hidden=5, epochs=4)
    path = run.network.save(tmp_path / "net.npz")
    with zipfile.ZipFile(path) as zf:
        record = json.loads(np.load(zf.open("record.npy")).tobytes().decode())
    assert record["format"] == "uavstudy-network" and record["format_version"] == FORMAT_VERSION
    assert record["activation"] == {"name": "swish", "beta": 0.5}
    assert record["hidden"] == 5 and record["n_outputs"] == 201
    assert record["metadata"]["seed"] == 3 and "package_version" in record


def test_same_network_same_bytes_and_no_temporary_left(tmp_path, swarm):
    x, t = prediction_problem(swarm, "y")
    net = fitnet(x, t, hidden=3, rng=0)
    a = net.save(tmp_path / "a.npz").read_bytes()
    b = net.save(tmp_path / "b.npz").read_bytes()
    assert a == b
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.npz", "b.npz"]


def test_a_custom_activation_round_trips_once_registered(tmp_path, swarm, clean_registry):
    x, t = prediction_problem(swarm, "x")
    net = fitnet(x, t, hidden=3, activation=ScaledSoftsign(a=2.0), rng=0)
    path = net.save(tmp_path / "soft.npz")
    with pytest.raises(InputError, match="not registered in this session") as err:
        Network.load(path)
    assert "\n" not in str(err.value) and "register_activation" in str(err.value)
    register_activation("softsign_a", ScaledSoftsign)  # any name: the class is what counts
    back = Network.load(path)
    assert back.activation == ScaledSoftsign(a=2.0)
    np.testing.assert_array_equal(back.predict(x), net.predict(x))


def test_corrupt_and_foreign_files_give_one_line(tmp_path, swarm):
    x, t = prediction_problem(swarm, "x")
    good = fitnet(x, t, hidden=3, rng=0).save(tmp_path / "good.npz")
    data = good.read_bytes()
    cases = {}
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    cases["cut.npz"] = "corrupt or not|not a zip"
    (tmp_path / "noise.npz").write_bytes(bytes(range(256)) * 8)
    cases["noise.npz"] = "not a zip archive"
    swarm.save(tmp_path / "trajectories.npz")
    cases["trajectories.npz"] = "no network record; a trajectory file"
    np.savez(tmp_path / "other.npz", record=np.frombuffer(b'{"format": "x"}', dtype=np.uint8))
    cases["other.npz"] = "unknown record"
    newer = json.dumps({"format": "uavstudy-network", "format_version": FORMAT_VERSION + 1})
    np.savez(tmp_path / "newer.npz", record=np.frombuffer(newer.encode(), dtype=np.uint8))
    cases["newer.npz"] = "newer than this uavstudy reads"
    cases["missing.npz"] = "does not exist"
    with zipfile.ZipFile(good) as zf, zipfile.ZipFile(tmp_path / "bad_shape.npz", "w") as out:
        for name in zf.namelist():
            blob = zf.read(name)
            if name == "W2.npy":
                arr = np.load(zf.open(name))
                import io
                buf = io.BytesIO()
                np.save(buf, arr[:-1])
                blob = buf.getvalue()
            out.writestr(name, blob)
    cases["bad_shape.npz"] = "W2 has shape"
    for name, message in cases.items():
        with pytest.raises(InputError, match=message) as err:
            Network.load(tmp_path / name)
        assert "\n" not in str(err.value), name


def test_a_failed_save_leaves_the_good_file(tmp_path, swarm):
    x, t = prediction_problem(swarm, "x")
    net = fitnet(x, t, hidden=3, rng=0)
    path = net.save(tmp_path / "net.npz")
    before = path.read_bytes()
    broken = net.with_parameters(net.parameters(), note=object())  # not JSON
    with pytest.raises(InputError, match="metadata must hold JSON values"):
        broken.save(path)
    assert path.read_bytes() == before
    with pytest.raises(InputError, match="does not exist"):
        net.save(tmp_path / "no" / "net.npz")
    with pytest.raises(InputError, match="is a folder"):
        net.save(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["net.npz"]


def test_reprs_are_short(swarm):
    run = train_axis(swarm, "x", "tanh", hidden=3, epochs=3)
    for obj in (run, run.record, run.network):
        text = repr(obj)
        assert len(text) <= 200 and "\n" not in text and "array" not in text, text
        html = obj._repr_html_()
        assert html.startswith("<table>") and len(html) < 1500
    assert repr(run.network) == "Network(3 -> 3 tanh -> 201 linear (+0 constant); 816 parameters)"
    assert run.to_frame().index.tolist() == ["train", "val", "test"]
    assert run.to_frame().loc["test", "mse"] == run.metrics["test"]["mse"]
    assert run.record.to_frame().index.name == "epoch"
    summary = run.summary()
    json.dumps(summary)  # JSON-able
    assert summary["test_mse_m2"] == run.metrics["test"]["mse"]
    assert summary["n_test_uavs"] == len(run.split[2]) and summary["seconds"] > 0
    json.dumps(run.record.summary())
    json.dumps(run.network.summary())
    assert get_activation("tanh").config() == run.network.summary()["activation"]
