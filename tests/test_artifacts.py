"""Artifact I/O: bit-reproducible npz, atomic writes, no pickle, provenance with input hashes."""

import hashlib
import json

import numpy as np
import pytest

from models.runtime.errors import InputError
from pipeline.artifacts import atomic_path, provenance, read_npz, write_npz


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_same_arrays_give_bit_identical_files(tmp_path):
    arrays = {
        "time": np.linspace(0, 1, 11),
        "rr.wheel_z": np.arange(11.0) * 1e-3,
        "name": np.array("tet10"),
    }
    src = tmp_path / "input.toml"
    src.write_text("a = 1\n")
    prov = provenance("test", {"step": 1e-3}, {"params": src})
    write_npz(tmp_path / "a.npz", arrays, prov)
    write_npz(tmp_path / "b.npz", dict(reversed(list(arrays.items()))), prov)
    assert _sha(tmp_path / "a.npz") == _sha(tmp_path / "b.npz")
    back = read_npz(tmp_path / "a.npz", required=("time",))
    np.testing.assert_array_equal(back["rr.wheel_z"], arrays["rr.wheel_z"])
    meta = json.loads((tmp_path / "a.json").read_text())
    assert meta["inputs"]["params"]["sha256"] == hashlib.sha256(b"a = 1\n").hexdigest()
    assert meta["versions"]["numpy"] == np.__version__


def test_failed_write_leaves_nothing(tmp_path):
    target = tmp_path / "out.npz"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"partial")
            raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []


def test_object_arrays_are_refused(tmp_path):
    with pytest.raises(TypeError, match="pickle"):
        write_npz(
            tmp_path / "x.npz",
            {"bad": np.array([{"a": 1}], dtype=object)},
            provenance("test", {}, {}),
        )
    assert not (tmp_path / "x.npz").exists()


def test_missing_key_names_file_and_field(tmp_path):
    write_npz(tmp_path / "a.npz", {"time": np.zeros(3)}, provenance("test", {}, {}))
    with pytest.raises(InputError, match=r"a\.npz: arm\.modal_q: expected"):
        read_npz(tmp_path / "a.npz", required=("arm.modal_q",))
