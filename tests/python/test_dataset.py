"""kinecal.dataset (python/kinecal/dataset.py): a `kinecal dataset` file read as episodes of
numpy arrays, checked against h5py's own reading of it; usable as a map-style data source
(len, indexing, iteration, pickling for worker processes); its pictures with their labels one
sample at a time (Pictures), and their COCO export (scripts/export-coco) checked against COCO's
field list and decoded back to the stored labels."""
import json
import os
import pickle
import struct
import subprocess
import sys
import zlib

import h5py
import numpy as np
import pytest

import kinecal
from kinecal.dataset import (Dataset, Pictures, _plain_name, export_coco, rle_decode, rle_encode,
                             samples)
from conftest import SOURCE_DIR, cli

SCENARIO = os.path.join(SOURCE_DIR, "scenarios", "dataset_ur10_pair.yaml")


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    path = tmp_path_factory.mktemp("dataset") / "data.h5"
    cli("dataset", SCENARIO, "--episodes", 2, "--jobs", 2, "--quiet", "--out", path)
    return path


def test_episodes_are_dicts_of_the_files_arrays(data):
    ds = Dataset(data)
    assert len(ds) == 2 and ds.episode_count == 2 and ds.layout_version == 3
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
            clock = e["calibration"]["clock"]
            assert clock["timing"] == "none" and "applied_offset_s" not in clock
            assert clock["true_offset_s"] == g["calibration/clock"].attrs["true_offset_s"]
            latency = [e["drawn"]["robots.%d.sampling.latency_s" % r] for r in (0, 1)]
            assert abs(clock["true_offset_s"] - (latency[1] - latency[0])) < 3e-4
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


# --- Pictures and the COCO export (dataset.images.labels) -------------------------------------

VISION = os.path.join(SOURCE_DIR, "scenarios", "dataset_ur10_vision.yaml")


@pytest.fixture(scope="module")
def vision(tmp_path_factory):
    path = tmp_path_factory.mktemp("vision") / "vision.h5"
    cli("dataset", VISION, "--episodes", 1, "--images", "--jobs", 2, "--quiet", "--out", path)
    return path


def test_pictures_are_the_files_arrays_one_per_picture_and_camera(vision):
    pics = Pictures(vision)
    assert pics.labels == ("depth", "segmentation", "keypoints")
    assert pics.cameras == ("front", "oblique")
    names = list(pics.segmentation_names)  # the arms' links, the coupler, the 2 distractors
    assert names[0] == "background" and names[15] == "coupler"
    assert names[16:] == ["distractor/0", "distractor/1"]
    assert len(pics.keypoint_names) == 16 and pics.keypoint_names[7] == "robot1/flange"
    with h5py.File(vision, "r") as f:
        e = f["episodes/000000"]
        counts = [e[s]["images/pose"].shape[0] for s in ("calibration", "evaluation")]
        assert len(pics) == 2 * sum(counts)
        s = pics[2 * counts[0] + 3]  # evaluation, picture 1, oblique
        g = e["evaluation/images"]
        assert (s["session"], s["camera"], s["pose"]) == ("evaluation", "oblique", int(g["pose"][1]))
        np.testing.assert_array_equal(s["rgb"], g["oblique"][1])
        np.testing.assert_array_equal(s["depth"], g["oblique_depth"][1])
        np.testing.assert_array_equal(s["segmentation"], g["oblique_segmentation"][1])
        np.testing.assert_array_equal(s["K"], g["oblique_K"][()])
    h, w = s["depth"].shape
    assert s["rgb"].shape == (h, w, 3) and s["rgb"].dtype == np.uint8
    assert s["depth"].dtype == np.float32 and s["segmentation"].dtype == np.uint16
    assert s["keypoints"].shape == (16, 3) and s["visibility"].dtype == np.uint8
    assert s["q1_true_rad"].shape == (6,) and np.abs(s["q1_rad"] - s["q1_true_rad"]).max() < 1e-3
    np.testing.assert_allclose(s["T_W_C"] @ s["T_C_M1"], s["T_W_M1"], atol=1e-12)
    np.testing.assert_allclose(s["T_W_C"] @ s["T_C_M2"], s["T_W_M2"], atol=1e-12)
    # The keypoints are the world points projected with K: what a vision model learns.
    for p_W, uvz in zip(s["keypoints_W_m"], s["keypoints"]):
        p_C = np.linalg.inv(s["T_W_C"]) @ np.append(p_W, 1.0)
        np.testing.assert_allclose((s["K"] @ p_C[:3]) / p_C[2], [uvz[0], uvz[1], 1.0], atol=1e-9)
        assert abs(p_C[2] - uvz[2]) < 1e-9
    again = pickle.loads(pickle.dumps(pics))
    np.testing.assert_array_equal(again[0]["depth"], pics[0]["depth"])
    with pytest.raises(IndexError):
        pics[len(pics)]
    assert Pictures(vision, cameras=["front"], sessions=("evaluation",)).__len__() == counts[1]


def test_visible_keypoints_show_their_robot_at_their_depth(vision):
    pics = Pictures(vision)
    names = pics.segmentation_names
    with h5py.File(vision, "r") as f:
        sigma = {name: json.loads(e.attrs["parameters"])["appearance.sensor.depth_noise_sigma_m"]
                 for name, e in f["episodes"].items()}
    seen = 0
    for s in pics:
        for name, (u, v, z), vis in zip(pics.keypoint_names, s["keypoints"], s["visibility"]):
            if vis != 2:
                continue
            col, row = int(np.floor(u + 0.5)), int(np.floor(v + 0.5))
            part = names[s["segmentation"][row, col]]
            assert part.startswith(name[:7]) or part == "coupler", (name, part)
            # (the stored depth has the sensor's noise, drawn per episode)
            assert z - 0.2 < s["depth"][row, col] <= z + 1e-3 + 6 * sigma[s["episode"]], name
            seen += 1
    assert seen > 0.5 * 16 * len(pics)
    # The sky has no depth; every pixel of a robot has some.
    s = pics[0]
    assert np.all(s["depth"][s["segmentation"] > 0] > 0)


def test_a_dataset_without_labels_has_pictures_only(tmp_path):
    path = tmp_path / "plain.h5"
    cli("dataset", SCENARIO, "--episodes", 1, "--images", "--quiet", "--out", path)
    pics = Pictures(path)
    assert pics.labels == () and pics.segmentation_names is None and len(pics) > 0
    assert "depth" not in pics[0] and pics[0]["rgb"].dtype == np.uint8
    with pytest.raises(ValueError, match="no segmentation or keypoints labels"):
        export_coco(path, tmp_path / "coco")
    assert not (tmp_path / "coco").exists(), "nothing written for bad input"


def read_png(path, filters=(0,)):
    """(H,W,3) of an 8-bit RGB PNG read by hand, its rows filtered with one of `filters`: 0 (none:
    what write_png writes) or 1 (SUB: what the C++ export's libpng writer writes,
    sim/render/src/png_io.cc)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, chunks = 8, {}
    while at < len(data):
        n = struct.unpack(">I", data[at:at + 4])[0]
        kind = data[at + 4:at + 8]
        body = data[at + 8:at + 8 + n]
        assert struct.unpack(">I", data[at + 8 + n:at + 12 + n])[0] == zlib.crc32(kind + body)
        chunks[kind] = chunks.get(kind, b"") + body
        at += 12 + n
    w, h, depth, colour = struct.unpack(">IIBB", chunks[b"IHDR"][:10])
    assert (depth, colour) == (8, 2)
    raw = np.frombuffer(zlib.decompress(chunks[b"IDAT"]), dtype=np.uint8).reshape(h, 1 + 3 * w)
    assert set(raw[:, 0]) <= set(filters)
    rgb = raw[:, 1:].reshape(h, w, 3).astype(np.int64)
    sub = raw[:, 0] == 1
    rgb[sub] = np.cumsum(rgb[sub], axis=1) % 256  # SUB: each byte plus the pixel's to its left
    return rgb.astype(np.uint8)


# COCO's published field list (cocodataset.org/#format-data, "Object Keypoint Detection").
IMAGE_FIELDS = {"id", "width", "height", "file_name"}
ANNOTATION_FIELDS = {"id", "image_id", "category_id", "segmentation", "area", "bbox", "iscrowd",
                     "keypoints", "num_keypoints"}
CATEGORY_FIELDS = {"id", "name", "supercategory", "keypoints", "skeleton"}


def test_coco_export_follows_the_format_and_decodes_to_the_stored_labels(vision, tmp_path):
    out = tmp_path / "coco"
    r = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "scripts", "export-coco"),
                        str(vision), str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    assert r.returncode == 0, r.stderr
    coco = json.load(open(out / "annotations.json"))
    assert {"images", "annotations", "categories"} <= set(coco)
    assert len(coco["categories"]) == 1, "two UR10s: one category"
    cat = coco["categories"][0]
    assert CATEGORY_FIELDS <= set(cat)
    n = len(cat["keypoints"])
    assert cat["keypoints"][0] == "base" and cat["keypoints"][-1] == "flange" and n == 8
    assert all(1 <= a <= n and 1 <= b <= n and a != b for a, b in cat["skeleton"])
    pics = Pictures(vision)
    assert len(coco["images"]) == len(pics)
    assert len({i["id"] for i in coco["images"]}) == len(coco["images"])
    assert len({a["id"] for a in coco["annotations"]}) == len(coco["annotations"])
    by_image = {}
    for a in coco["annotations"]:
        by_image.setdefault(a["image_id"], []).append(a)
    for image, s in zip(coco["images"], pics):
        assert IMAGE_FIELDS <= set(image)
        rgb = read_png(out / image["file_name"])
        assert rgb.shape == (image["height"], image["width"], 3)
        np.testing.assert_array_equal(rgb, s["rgb"])
        anns = by_image[image["id"]]
        assert sorted(a["robot"] for a in anns) == [1, 2]
        for a in anns:
            assert ANNOTATION_FIELDS <= set(a) and a["category_id"] == cat["id"] and a["iscrowd"] == 0
            k = np.array(a["keypoints"], dtype=float).reshape(n, 3)
            assert set(k[:, 2]) <= {0, 1, 2} and a["num_keypoints"] == int(np.sum(k[:, 2] > 0))
            assert np.all(k[k[:, 2] == 0, :2] == 0), "COCO: unlabelled keypoints at (0, 0)"
            first = 8 * (a["robot"] - 1)
            np.testing.assert_array_equal(k[:, 2], s["visibility"][first:first + 8])
            labelled = k[:, 2] > 0
            np.testing.assert_allclose(k[labelled, :2], s["keypoints"][first:first + 8][labelled, :2])
            mask = rle_decode(a["segmentation"])
            ids = [i for i, name in enumerate(pics.segmentation_names)
                   if name.startswith("robot%d/" % a["robot"])]
            np.testing.assert_array_equal(mask, np.isin(s["segmentation"], ids))
            assert a["area"] == int(mask.sum()) > 0
            x, y, w, h = a["bbox"]
            rows, cols = np.nonzero(mask)
            assert (x, y, x + w - 1, y + h - 1) == (cols.min(), rows.min(), cols.max(), rows.max())
            np.testing.assert_allclose(np.array(a["T_C_M"]), s["T_C_M%d" % a["robot"]])


def test_cli_export_coco_is_pythons_export(vision, tmp_path):
    """`kinecal dataset ... --export-coco DIR` (C++, on a dataset that is already complete) writes
    the annotations python's export_coco writes, and PNGs of the same pixels."""
    r = cli("dataset", VISION, "--episodes", 1, "--images", "--jobs", 2, "--quiet", "--out", vision,
            "--export-coco", tmp_path / "cpp")
    assert "already holds this dataset" in r.stdout and "COCO export:" in r.stdout
    export_coco(vision, tmp_path / "py")
    cpp = json.load(open(tmp_path / "cpp" / "annotations.json"))
    py = json.load(open(tmp_path / "py" / "annotations.json"))
    assert cpp == py
    assert len(cpp["images"]) > 0
    for image in cpp["images"]:
        np.testing.assert_array_equal(read_png(tmp_path / "cpp" / image["file_name"], (0, 1)),
                                      read_png(tmp_path / "py" / image["file_name"]))
    # Without the labels it needs, nothing is simulated or written: exit 2.
    r = cli("dataset", SCENARIO, "--episodes", 1, "--images", "--quiet", "--out",
            tmp_path / "plain.h5", "--export-coco", tmp_path / "none", expect=2)
    assert "--export-coco" in r.stderr and "segmentation and keypoints" in r.stderr
    assert not (tmp_path / "plain.h5").exists() and not (tmp_path / "none").exists()


def test_rle_round_trip_and_bad_names():
    rng = np.random.default_rng(3)
    for mask in (rng.random((7, 5)) > 0.5, np.ones((3, 4), bool), np.zeros((2, 2), bool)):
        rle = rle_encode(mask)
        assert rle["size"] == list(mask.shape) and sum(rle["counts"]) == mask.size
        np.testing.assert_array_equal(rle_decode(rle), mask)
    assert rle_encode(np.array([[True, False]]))["counts"] == [0, 1, 1], "starts with zeros"
    assert rle_encode(np.array([[False, True], [True, True]]))["counts"] == [1, 3], "column-major"
    with pytest.raises(ValueError):
        _plain_name("../etc", "camera")
    with pytest.raises(ValueError):
        _plain_name("a/b", "camera")
    assert _plain_name("front_2", "camera") == "front_2"
