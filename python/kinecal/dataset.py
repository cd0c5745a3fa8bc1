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
    e["calibration"]["clock"]["true_offset_s"]    # robot 2's clock against robot 1's (layout 3)

:class:`Pictures` is the same for the pictures of a dataset made with ``--images``: one sample
per picture and camera, a dict of numpy arrays (colour, and with ``dataset.images.labels`` the
depth, segmentation, keypoints, the bases in the camera, the joint values), for training a
vision model::

    from kinecal.dataset import Pictures
    pics = Pictures("data.h5")
    s = pics[0]
    s["rgb"], s["depth"], s["segmentation"]       # (H,W,3) uint8, (H,W) float32 m, (H,W) uint16
    s["keypoints"], s["visibility"]               # (N,3) u, v [px], z [m]; (N,) 0/1/2 as COCO
    s["K"], s["T_C_M1"], s["T_C_M2"]              # (3,3); (4,4) the bases in the camera
    pics.segmentation_names, pics.keypoint_names  # id -> name

:func:`export_coco` writes them as COCO keypoints + masks JSON beside PNG files.

Only h5py (Debian's python3-h5py) and numpy are needed; the compiled module is not.
"""

import json
import os
import re
import struct
import zlib

import numpy as np

LAYOUT_VERSIONS = (1, 2, 3)
SESSIONS = ("calibration", "evaluation")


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


class _File:
    """A dataset file opened lazily in each process that reads it (h5py handles do not survive
    a fork), checked for a layout this reader knows."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self._file = None
        self._pid = None
        f = self._open()
        version = int(f.attrs.get("layout_version", -1))
        if version not in LAYOUT_VERSIONS:
            raise ValueError("%s: layout_version %d is not one this reader knows (%s)"
                             % (self.path, version, LAYOUT_VERSIONS))
        self.layout_version = version

    def _open(self):
        import h5py

        if self._file is None or self._pid != os.getpid():
            self._file = h5py.File(self.path, "r")
            self._pid = os.getpid()
        return self._file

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


class Dataset(_File):
    """The episodes of one dataset file, in episode order.

    path: the .h5 file. status: keep only episodes with this status ('ok' by default; None for
    every episode, the failed ones then have no sessions). transform: applied to each episode
    dict before it is returned (as torchvision's datasets do).
    """

    def __init__(self, path, status="ok", transform=None):
        super().__init__(path)
        self.transform = transform
        f = self._open()
        self.kinecal_version = _value(f.attrs["kinecal_version"])
        self.scenario = _value(f.attrs["scenario"])
        self.seed = int(f.attrs["seed"])
        self.episode_count = int(f.attrs["episodes"])
        names = sorted(f["episodes"].keys())
        if status is not None:
            names = [n for n in names if _value(f["episodes"][n].attrs["status"]) == status]
        self.names = names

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


def samples(episode, session="calibration", robot=1):
    """One robot's logged samples of an episode as (features, labels): features (N,7) =
    [arrival_time_s, q_rad[0..5]], labels (N,) uint8 = the true stationary label — the
    segmentation task of docs/dataset.md."""
    r = episode[session]["robot%d" % robot]
    x = np.column_stack([r["arrival_time_s"], r["q_rad"]])
    return x, r["label_stationary"]


class Pictures(_File):
    """One sample per picture and camera of a dataset made with ``--images``, in episode,
    session, picture, camera order: a map-style data source (``len``, ``[i]``) as
    :class:`Dataset` is.

    cameras: the cameras to read (default: every camera of the file's first pictures); sessions:
    which sessions' pictures; transform: applied to each sample dict before it is returned.

    A sample holds ``rgb`` (H,W,3) uint8, ``K`` (3,3), ``T_W_C`` (4,4) and the truth
    ``T_M1_M2``, ``T_W_M1``, ``T_W_M2``; with the labels of ``dataset.images.labels`` also
    ``depth`` (H,W) float32 [m], ``segmentation`` (H,W) uint16 (ids into
    ``segmentation_names``), ``keypoints`` (N,3) [u, v, z], ``visibility`` (N,) uint8,
    ``T_C_M1``, ``T_C_M2`` (4,4), ``q1_true_rad``, ``q2_true_rad``, ``q1_rad``, ``q2_rad``
    (dof,); and ``episode``, ``session``, ``camera``, ``pose``, ``time_s``.
    """

    def __init__(self, path, cameras=None, sessions=SESSIONS, transform=None):
        super().__init__(path)
        self.transform = transform
        f = self._open()
        self.labels = tuple(x for x in _value(f.attrs.get("labels", "")).split(",") if x)
        self.segmentation_names = None
        self.keypoint_names = None
        self._index = []  # (episode name, session, camera, picture)
        for name in sorted(f["episodes"].keys()):
            e = f["episodes"][name]
            if _value(e.attrs["status"]) != "ok":
                continue
            for session in sessions:
                if "images" not in e[session]:
                    continue
                g = e[session]["images"]
                if cameras is None:
                    cameras = [k for k in sorted(g.keys()) if k + "_K" in g]
                if self.segmentation_names is None and "segmentation_names" in g:
                    self.segmentation_names = [_value(x) for x in g["segmentation_names"][()]]
                if self.keypoint_names is None and "keypoint_names" in g:
                    self.keypoint_names = [_value(x) for x in g["keypoint_names"][()]]
                for k in range(g["pose"].shape[0]):
                    for camera in cameras:
                        self._index.append((name, session, camera, k))
        self.cameras = tuple(cameras or ())

    def __len__(self):
        return len(self._index)

    def __getitem__(self, i):
        name, session, camera, k = self._index[i]  # IndexError past the end
        e = self._open()["episodes"][name]
        g = e[session]["images"]
        s = {"episode": name, "session": session, "camera": camera,
             "pose": int(g["pose"][k]), "time_s": float(g["time_s"][k]),
             "rgb": g[camera][k], "K": g[camera + "_K"][()], "T_W_C": g[camera + "_T_W_C"][k]}
        for key in ("T_M1_M2", "T_W_M1", "T_W_M2"):
            s[key] = e["truth"][key][()]
        optional = {"depth": camera + "_depth", "segmentation": camera + "_segmentation",
                    "keypoints": camera + "_keypoints",
                    "visibility": camera + "_keypoint_visibility",
                    "T_C_M1": camera + "_T_C_M1", "T_C_M2": camera + "_T_C_M2",
                    "keypoints_W_m": "keypoints_W_m"}
        for r in (1, 2):
            optional["q%d_true_rad" % r] = "robot%d_q_true_rad" % r
            optional["q%d_rad" % r] = "robot%d_q_rad" % r
        for key, path in optional.items():
            if path in g:
                s[key] = g[path][k]
        return self.transform(s) if self.transform is not None else s

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]


# --- COCO export -----------------------------------------------------------------------------

_PLAIN_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def _plain_name(name, what):
    """`name` if it can be part of a file name (no directory, no '..'); ValueError otherwise."""
    if not _PLAIN_NAME.match(name) or ".." in name:
        raise ValueError("%s %r cannot be part of a file name" % (what, name))
    return name


def write_png(path, rgb):
    """Writes an (H,W,3) uint8 array as an 8-bit RGB PNG (zlib only, no filters)."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    h, w, c = rgb.shape
    if c != 3:
        raise ValueError("write_png: expected (H,W,3), got %s" % (rgb.shape,))
    raw = b"".join(b"\x00" + rgb[r].tobytes() for r in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


def rle_encode(mask):
    """COCO's uncompressed run-length encoding of a (H,W) boolean mask: {"size": [H, W],
    "counts": [...]}, runs in column-major order, starting with a run of zeros (maybe empty)."""
    mask = np.asarray(mask, dtype=bool)
    flat = mask.ravel(order="F").astype(np.int8)
    change = np.flatnonzero(np.diff(flat)) + 1
    counts = np.diff(np.concatenate([[0], change, [flat.size]])).tolist()
    if flat.size and flat[0]:
        counts = [0] + counts
    return {"size": [int(mask.shape[0]), int(mask.shape[1])], "counts": [int(c) for c in counts]}


def rle_decode(rle):
    """The (H,W) boolean mask of an uncompressed COCO run-length encoding."""
    h, w = rle["size"]
    flat = np.zeros(h * w, dtype=bool)
    at, value = 0, False
    for n in rle["counts"]:
        flat[at:at + n] = value
        at += n
        value = not value
    if at != h * w:
        raise ValueError("RLE counts sum to %d, not %d x %d" % (at, h, w))
    return flat.reshape((w, h)).T


def _robot_part(names, robot):
    prefix = "robot%d/" % robot
    return [i for i, n in enumerate(names) if n.startswith(prefix)], prefix


def export_coco(path, out_dir, cameras=None, sessions=SESSIONS):
    """Writes the pictures of a dataset made with ``--images`` and the labels ``segmentation``
    and ``keypoints`` as COCO keypoints + masks: ``out_dir/images/*.png`` and
    ``out_dir/annotations.json`` (written to a temporary name and renamed). One image per picture
    and camera, one annotation per robot: its keypoints as [u, v, visibility] triples (COCO's
    0 = outside the picture, then u = v = 0; 1 = occluded; 2 = visible; u, v are OpenCV pixel
    coordinates, the top-left pixel's centre at (0, 0)), its mask (every link of that robot) as
    uncompressed RLE with area and bbox, and the truth ``T_C_M`` (the robot's base in the camera).
    One category per distinct keypoint list ("robot" when both arms have the same), with the
    chain base -> joints -> flange as skeleton. Returns the annotation dict."""
    pics = Pictures(path, cameras=cameras, sessions=sessions)
    missing = [x for x in ("segmentation", "keypoints") if x not in pics.labels]
    if missing:
        raise ValueError("%s: has no %s labels (dataset.images.labels)" % (path, " or ".join(missing)))
    out_dir = os.fspath(out_dir)
    os.makedirs(os.path.join(out_dir, "images"), exist_ok=True)
    kp_names, seg_names = pics.keypoint_names, pics.segmentation_names
    robots = {}
    for r in (1, 2):
        kp_index, prefix = _robot_part(kp_names, r)
        seg_ids, _ = _robot_part(seg_names, r)
        robots[r] = (kp_index, [kp_names[i][len(prefix):] for i in kp_index], seg_ids)
    categories = []
    category_of = {}
    for r in (1, 2):
        names = robots[r][1]
        for c in categories:
            if c["keypoints"] == names:
                category_of[r] = c["id"]
                break
        else:
            cid = len(categories) + 1
            categories.append({"id": cid, "name": "robot%d" % r, "supercategory": "robot",
                               "keypoints": names,
                               "skeleton": [[i + 1, i + 2] for i in range(len(names) - 1)]})
            category_of[r] = cid
    if len(categories) == 1:
        categories[0]["name"] = "robot"
    images, annotations = [], []
    for i in range(len(pics)):
        s = pics[i]
        h, w = s["segmentation"].shape
        file_name = "images/%s_%s_%02d_%s.png" % (
            _plain_name(s["episode"], "episode"), _plain_name(s["session"], "session"), s["pose"],
            _plain_name(s["camera"], "camera"))
        write_png(os.path.join(out_dir, file_name), s["rgb"])
        image_id = i + 1
        images.append({"id": image_id, "file_name": file_name, "width": int(w), "height": int(h),
                       "episode": s["episode"], "session": s["session"], "camera": s["camera"],
                       "pose": s["pose"], "time_s": s["time_s"], "K": s["K"].tolist(),
                       "T_W_C": s["T_W_C"].tolist()})
        for r in (1, 2):
            kp_index, _, seg_ids = robots[r]
            triples = []
            for k in kp_index:
                v = int(s["visibility"][k])
                u, vv = (float(s["keypoints"][k][0]), float(s["keypoints"][k][1])) if v else (0.0, 0.0)
                triples += [u, vv, v]
            mask = np.isin(s["segmentation"], seg_ids)
            rows, cols = np.nonzero(mask)
            bbox = ([int(cols.min()), int(rows.min()), int(cols.max() - cols.min() + 1),
                     int(rows.max() - rows.min() + 1)] if rows.size else [0, 0, 0, 0])
            annotations.append({
                "id": len(annotations) + 1, "image_id": image_id, "category_id": category_of[r],
                "robot": r, "keypoints": triples,
                "num_keypoints": int(sum(1 for t in triples[2::3] if t > 0)),
                "segmentation": rle_encode(mask), "area": int(mask.sum()), "bbox": bbox,
                "iscrowd": 0, "T_C_M": s["T_C_M%d" % r].tolist()})
    coco = {"info": {"description": "kinecal dataset %s" % os.path.basename(pics.path),
                     "version": "1.0"},
            "licenses": [], "images": images, "annotations": annotations,
            "categories": categories}
    target = os.path.join(out_dir, "annotations.json")
    tmp = target + ".tmp-%d" % os.getpid()
    with open(tmp, "w") as f:
        json.dump(coco, f)
    os.replace(tmp, target)
    pics.close()
    return coco
