"""kinecal.dataset (python/kinecal/dataset.py): a `kinecal dataset` file read as episodes of
numpy arrays, checked against h5py's own reading of it; usable as a map-style data source
(len, indexing, iteration, pickling for worker processes)."""
import os
import pickle

import h5py
import numpy as np
import pytest

import kinecal
from kinecal.dataset import Dataset, samples
from conftest import SOURCE_DIR, cli

SCENARIO = os.path.join(SOURCE_DIR, "scenarios", "dataset_ur10_pair.yaml")


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    path = tmp_path_factory.mktemp("dataset") / "data.h5"
    cli("dataset", SCENARIO, "--episodes", 2, "--jobs", 2, "--quiet", "--out", path)
    return path


def test_episodes_are_dicts_of_the_files_arrays(data):
    ds = Dataset(data)
    assert len(ds) == 2 and ds.episode_count == 2 and ds.layout_version == 2
    assert ds.seed == 7 and "dataset_ur10_pair" in ds.scenario
    with h5py.File(data, "r") as f:
        for i, e in enumerate(ds):
            g = f["episodes"]["%06d" % i]
            assert e["index"] == i and e["status"] == "ok" and e["seed"] == g.attrs["seed"]
            np.testing.assert_array_equal(e["truth"]["T_M1_M2"], g["truth/T_M1_M2"][()])
            r1 = e["calibration"]["robot1"]
            assert r1["q_rad"].dtype == np.float64 and r1["q_rad"].shape[1] == 6
            np.testing.assert_array_equal(r1["q_rad"], g["calibration/robot1/q_rad"][()])
            assert r1["label_stationary"].dtype == np.uint8
            assert e["calibration"]["targets"] == g["calibration"].attrs["targets"]
            assert e["calibration"]["pipeline"]["timeline"] == "robot1"
            assert isinstance(e["drawn"], dict) and len(e["drawn"]) > 0
            assert set(e["drawn"]) == set(e["parameters"])  # numbers as arrays, words as attributes


def test_samples_and_transform(data):
    x, y = samples(Dataset(data)[1], "evaluation", 2)
    assert x.shape[1] == 7 and x.shape[0] == y.shape[0] and set(np.unique(y)) <= {0, 1}
    ds = Dataset(data, transform=lambda e: e["truth"]["T_E1_E2"])
    assert ds[0].shape == (4, 4)
    with pytest.raises(IndexError):
        ds[2]


def test_pickled_dataset_reopens_the_file(data):
    ds = Dataset(data)
    first = ds[0]["truth"]["T_M1_M2"]
    again = pickle.loads(pickle.dumps(ds))
    np.testing.assert_array_equal(again[0]["truth"]["T_M1_M2"], first)
    again.close()
    ds.close()


def test_not_a_dataset(tmp_path):
    path = tmp_path / "other.h5"
    with h5py.File(path, "w") as f:
        f.attrs["layout_version"] = 99
    with pytest.raises(ValueError, match="layout_version 99"):
        Dataset(path)
