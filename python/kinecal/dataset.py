"""Reading `kinecal dataset` files (docs/dataset.md) as dicts of numpy arrays.

:class:`Dataset` is a map-style data source: ``len(ds)`` and ``ds[i]`` (an episode as a dict), so
``torch.utils.data.DataLoader(ds, ...)`` or any JAX/numpy loop takes it as it is, without kinecal
depending on either. The file is opened lazily in each process that reads it, so DataLoader
workers (forked processes) each get their own HDF5 handle::

    from kinecal.dataset import Dataset
    ds = Dataset("data.h5")                       # episodes whose status is 'ok'
    e = ds[0]
    e["truth"]["T_M1_M2"]                         # (4,4)
    r1 = e["calibration"]["robot1"]
    x, y = r1["q_rad"], r1["label_stationary"]    # (N,6) float64, (N,) uint8
    e["drawn"]                                    # the drawn parameters, key -> value

Only h5py (Debian's python3-h5py) and numpy are needed; the compiled module is not.
"""

import json
import os

import numpy as np

LAYOUT_VERSIONS = (1, 2)


def _value(v):
    """An HDF5 attribute or dataset value as plain Python / numpy (strings decoded)."""
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.dtype.kind in ("O", "S"):
        return np.array([_value(x) for x in v.ravel()], dtype=object).reshape(v.shape)
    if isinstance(v, np.generic):
        return v.item()
    return v


def _read_group(g):
    """A group as a dict: datasets as numpy arrays, subgroups as dicts, attributes as values
    (an attribute never hides a dataset of the same name: it is then under '@name')."""
    import h5py

    out = {}
    for name, item in g.items():
        if isinstance(item, h5py.Group):
            out[name] = _read_group(item)
        else:
            out[name] = item[()]
    for name, v in g.attrs.items():
        out[name if name not in out else "@" + name] = _value(v)
    return out


class Dataset:
    """The episodes of one dataset file, in episode order.

    path: the .h5 file. status: keep only episodes with this status ('ok' by default; None for
    every episode, the failed ones then have no sessions). transform: applied to each episode
    dict before it is returned (as torchvision's datasets do).
    """

    def __init__(self, path, status="ok", transform=None):
        self.path = os.fspath(path)
        self.transform = transform
        self._file = None
        self._pid = None
        f = self._open()
        version = int(f.attrs.get("layout_version", -1))
        if version not in LAYOUT_VERSIONS:
            raise ValueError("%s: layout_version %d is not one this reader knows (%s)"
                             % (self.path, version, LAYOUT_VERSIONS))
        self.layout_version = version
        self.kinecal_version = _value(f.attrs["kinecal_version"])
        self.scenario = _value(f.attrs["scenario"])
        self.seed = int(f.attrs["seed"])
        self.episode_count = int(f.attrs["episodes"])
        names = sorted(f["episodes"].keys())
        if status is not None:
            names = [n for n in names if _value(f["episodes"][n].attrs["status"]) == status]
        self.names = names

    def _open(self):
        import h5py

        if self._file is None or self._pid != os.getpid():
            self._file = h5py.File(self.path, "r")
            self._pid = os.getpid()
        return self._file

    def __len__(self):
        return len(self.names)

    def __getitem__(self, i):
        if isinstance(i, str):
            name = i
        else:
            name = self.names[i]  # IndexError past the end ends a for loop, as for lists
        g = self._open()["episodes"][name]
        e = _read_group(g)
        # The episode's `parameters` attribute (JSON: drawn key -> value) beside the group of
        # the same name (the numeric values as arrays): parsed, under 'drawn'.
        params = e.pop("@parameters", None)
        if params is not None:
            e["drawn"] = json.loads(params)
        return self.transform(e) if self.transform is not None else e

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]

    def close(self):
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __getstate__(self):
        # Picklable for multiprocessing (DataLoader workers): the handle is reopened there.
        state = dict(self.__dict__)
        state["_file"] = None
        state["_pid"] = None
        return state


def samples(episode, session="calibration", robot=1):
    """One robot's logged samples of an episode as (features, labels): features (N,7) =
    [arrival_time_s, q_rad[0..5]], labels (N,) uint8 = the true stationary label — the
    segmentation task of docs/dataset.md."""
    r = episode[session]["robot%d" % robot]
    x = np.column_stack([r["arrival_time_s"], r["q_rad"]])
    return x, r["label_stationary"]
