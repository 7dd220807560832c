"""HDF5 output read back with h5py and compared with the JSON: `sand analyse --hdf5`,
sand.analyse(..., hdf5=) and `sand collide -o DIR --frames --hdf5`."""
import json
import os
import subprocess

import numpy as np
import pytest

import sand

h5py = pytest.importorskip("h5py")
SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SAND = os.environ.get("SAND_BINARY", "")
pytestmark = pytest.mark.skipif(not sand.have_hdf5(), reason="built without HDF5")


def need_cli():
    if not SAND or not os.path.exists(SAND):
        pytest.skip("sand binary not given (SAND_BINARY)")


def compare_points(group, points):
    assert group.attrs["count"] == str(len(points))
    for key in points[0]:
        ds = group[key]
        if key in ("F_m_over_m0", "F", "b_values"):
            lens = group[key + "_len"][()]
            for i, p in enumerate(points):
                want = np.asarray(p[key], dtype=float)
                assert lens[i] == len(want)
                np.testing.assert_array_equal(ds[i, : lens[i]], want)
                assert np.isnan(ds[i, lens[i]:]).all()
        elif key == "interval":  # {quantity: [lo, hi]} -> group of (n, 2) datasets
            for q in points[0][key]:
                want = np.asarray([p[key][q] for p in points], dtype=float)
                np.testing.assert_array_equal(ds[q][()], want)
        elif key == "b_frac":
            want = [np.nan if p[key] == "averaged" else p[key] for p in points]
            np.testing.assert_array_equal(ds[()], np.asarray(want, dtype=float))
        elif isinstance(points[0][key], str):
            assert list(ds.asstr()[()]) == [p[key] for p in points]
        elif isinstance(points[0][key], bool):
            assert ds.dtype == bool and list(ds[()]) == [p[key] for p in points]
        else:
            want = np.asarray([np.nan if p[key] is None else p[key] for p in points], dtype=float)
            np.testing.assert_array_equal(ds[()].astype(float), want)
    assert group["velocity"].attrs["units"] == "cm/s"
    assert group["F"].attrs["units"].startswith("1 (mass fraction")


def test_analyse_hdf5_matches_the_json(tmp_path):
    need_cli()
    study = os.path.join(SOURCE, "data", "studies", "tiny.toml")
    res = tmp_path / "t.jsonl"
    sand.sweep(study, res, jobs=1, fake=0.0)
    h5 = tmp_path / "a.h5"
    out = subprocess.run([SAND, "analyse", str(res), "--json", "--hdf5", str(h5), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, check=True)
    j = json.loads(out.stdout)
    with h5py.File(h5, "r") as f:
        assert f.attrs["format"] == "sand-analysis 1"
        assert json.loads(f.attrs["program"])["program"] == "sand"
        assert json.loads(f.attrs["inputs"]) == j["inputs"]
        assert f.attrs["study"] == "tiny" and f.attrs["collisions"] == j["collisions"] == 4
        compare_points(f["points"], j["points"])
        compare_points(f["per_b"], j["per_b"])
        # every table the CLI wrote under -o DIR/tables, cell by cell
        root = tmp_path / "out" / "tables"
        csvs = sorted(str(p.relative_to(root))[:-4] for p in root.rglob("*.csv"))
        assert csvs, "no tables written"
        found = []
        f["tables"].visit(lambda name: found.append(name[: -len("/values")]) if name.endswith("/values") else None)
        assert sorted(found) == csvs
        for name in csvs:
            t = sand.recipe.read_table(str(root / (name + ".csv")))
            g = f["tables"][name]
            np.testing.assert_array_equal(g["values"][()], t["values"])
            np.testing.assert_array_equal(g["rows"][()], t["rows"])
            np.testing.assert_array_equal(g["cols"][()], t["cols"])
            assert g.attrs["quantity"] == t["quantity"] and g.attrs["row_axis"] == t["row_axis"]
            for k, v in t["meta"].items():
                assert g.attrs[k] == v, k
    # the Python call writes the same file
    h5b = tmp_path / "b.h5"
    a = sand.analyse(res, hdf5=h5b)
    with h5py.File(h5b, "r") as f:
        np.testing.assert_array_equal(f["points"]["velocity"][()], a["table"]["velocity"])
        np.testing.assert_array_equal(f["points"]["q"][()], a["table"]["q"])
    with pytest.raises(ValueError, match="nonexistent"):
        sand.analyse(res, hdf5="/nonexistent/dir/x.h5")


def read_frames(path):
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        n = int(lines[i])
        t = float(lines[i + 1].split("Time=")[1].split()[0])
        rows = [l.split() for l in lines[i + 2: i + 2 + n]]
        frames.append((t, np.array([[float(x) for x in r[1:4]] for r in rows]), np.array([int(r[6]) for r in rows])))
        i += 2 + n
    return frames


def test_analyse_hdf5_into_the_new_output_folder(tmp_path):
    # `-o out --hdf5 out/x.h5`: out/ is made before the file; a missing folder is named.
    need_cli()
    res = tmp_path / "t.jsonl"
    sand.sweep(os.path.join(SOURCE, "data", "studies", "tiny.toml"), res, jobs=1, fake=0.0)
    out = tmp_path / "out"
    r = subprocess.run([SAND, "analyse", str(res), "-o", str(out), "--hdf5", str(out / "x.h5")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with h5py.File(out / "x.h5", "r") as f:
        assert f.attrs["format"] == "sand-analysis 1"
    r = subprocess.run([SAND, "analyse", str(res), "--hdf5", str(tmp_path / "nowhere" / "x.h5")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "folder" in r.stderr and "does not exist" in r.stderr


def test_collide_frames_hdf5(tmp_path):
    need_cli()
    d = tmp_path / "c"
    subprocess.run([SAND, "collide", "pca:n=10,seed=1", "pca:n=12,seed=2", "--v", "3m/s", "-o", str(d), "--frames",
                    "--hdf5", "--no-pictures"], check=True, capture_output=True)
    rec = json.load(open(d / "collision.json"))
    frames = read_frames(d / "frames.xyz")
    with h5py.File(d / "frames.h5", "r") as f:
        assert f.attrs["format"] == "sand-trajectory 1" and f.attrs["radius"] == 6e-5
        x, t, frag, origin = f["positions"][()], f["time"][()], f["fragment"][()], f["origin"][()]
        assert x.shape == (len(frames), 22, 3) and f["positions"].attrs["units"] == "cm"
        assert list(origin) == [0] * 10 + [1] * 12
    for k, (tk, xk, fk) in enumerate(frames):
        assert t[k] == tk
        np.testing.assert_array_equal(x[k], xk)
        np.testing.assert_array_equal(frag[k], fk)
    # the last frame's labels are the record's fragments
    assert sorted(np.bincount(frag[-1]), reverse=True) == [fr["n"] for fr in rec["fragments"]]
    r = subprocess.run([SAND, "collide", "pca:n=4", "pca:n=4", "--v", "1m/s", "--hdf5"], capture_output=True, text=True)
    assert r.returncode != 0 and "--hdf5 needs -o DIR and --frames" in r.stderr
