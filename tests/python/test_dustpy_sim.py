"""sand.dustpy with DustPy itself: the reduction to DustPy's own model reproduces DustPy's p
arrays, coagulation source, Jacobian and evolution to 1e-10, and a short run on the recipe
conserves mass. Skipped, with the reason, where dustpy is not importable (ctest runs this file
as python.dustpy with $SAND_DUSTPY_PYTHON or /work/venv-dustpy/bin/python; a user gets DustPy
with `pip install dustpy`)."""
import numpy as np
import pytest

dustpy = pytest.importorskip("dustpy", reason="dustpy is not importable by this interpreter (pip install dustpy)")

import sand.dustpy as sd  # noqa: E402

AU = 1.495978707e13
YR = 3.15576e7


def small_disk(vfrag=30.0, rho=1.67, Nr=8):
    """A few cells of DustPy's standard disk with a broad size distribution already in place,
    so that collisions stick, fragment and erode from the first step."""
    s = dustpy.Simulation()
    s.ini.grid.Nr = Nr
    s.ini.grid.rmin = 5 * AU
    s.ini.grid.rmax = 30 * AU
    s.ini.dust.vFrag = vfrag
    s.ini.dust.rhoMonomer = rho
    s.initialize()
    m = np.asarray(s.grid.m)
    prof = (m / m[0]) ** (1 / 6) * (m < 1e2)
    S = 0.01 * np.asarray(s.gas.Sigma)[:, None] * prof / prof.sum()
    s.dust.Sigma[...] = np.maximum(S, np.asarray(s.dust.SigmaFloor))
    s.update()
    s.writer = None
    s.verbosity = 0
    return s


def test_reduction_reproduces_dustpy():
    from dustpy.std import dust as std
    a, b = small_disk(), small_disk()
    c = sd.attach(b, model=sd.DustPyModel(v_frag=30.0), refresh_rtol=0.0)  # DustPy updates p_frag every step
    pa, pb = np.asarray(a.dust.p.frag), np.asarray(b.dust.p.frag)
    assert pa.max() > 0.5  # fragmentation really happens
    np.testing.assert_allclose(pb, pa, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.asarray(b.dust.p.stick), np.asarray(a.dust.p.stick), rtol=0, atol=1e-12)
    Sa, Sb = std.S_coag(a), c.S_coag(b)
    np.testing.assert_allclose(Sb, Sa, rtol=0, atol=1e-10 * np.abs(Sa).max())
    Ja, Jb = std.jacobian(a, a.t, 1e3 * YR), c.jacobian(b, b.t, 1e3 * YR)
    assert abs(Ja - Jb).max() <= 1e-10 * abs(Ja).max()
    for s in (a, b):
        s.t.snapshots = [30 * YR]
        s.run()
    Sa, Sb = np.asarray(a.dust.Sigma), np.asarray(b.dust.Sigma)
    assert float(a.t) == float(b.t)
    np.testing.assert_allclose(Sb, Sa, rtol=1e-10, atol=1e-10 * Sa.max())


def test_reduction_check_can_fail():
    """Another fragmentation velocity is visibly another evolution."""
    from dustpy.std import dust as std
    a, b = small_disk(), small_disk()
    c = sd.attach(b, model=sd.DustPyModel(v_frag=20.0))
    Sa, Sb = std.S_coag(a), c.S_coag(b)
    assert np.abs(Sb - Sa).max() > 1e-3 * np.abs(Sa).max()


def test_detach_gives_dustpy_back():
    from dustpy.std import dust as std
    b = small_disk(rho=2.65)
    c = sd.attach(b, fill=0.15)
    c.detach()
    a = small_disk(rho=2.65)
    a.dust.fill[...] = 0.15
    a.update()
    np.testing.assert_allclose(np.asarray(b.dust.p.frag), np.asarray(a.dust.p.frag), rtol=0, atol=1e-15)


def test_recipe_run_conserves_mass_and_reports():
    s = small_disk(rho=2.65, Nr=5)
    # a closed box: no transport, no gas evolution; only collisions change Sigma
    s.dust.v.rad[...] = 0.0
    s.dust.v.rad.updater = None
    s.dust.D[...] = 0.0
    s.dust.D.updater = None
    s.integrator.instructions = [i for i in s.integrator.instructions if "Gas" not in i.description]
    c = sd.attach(s, fill=lambda m: np.full(m.shape, 0.15))
    assert np.allclose(np.asarray(s.dust.fill), 0.15)
    rep = c.report()
    assert "bin(s) below it" in rep and "size" in rep and "hit-and-stick" in rep
    inner = slice(1, -1)
    m0 = np.asarray(s.dust.Sigma)[inner].sum(axis=1)
    s.t.snapshots = [100 * YR]
    s.run()
    m1 = np.asarray(s.dust.Sigma)[inner].sum(axis=1)
    assert np.max(np.abs(m1 / m0 - 1)) < 1e-10
    # the recipe did something: the distribution moved
    assert c.builds >= 1
    assert np.asarray(s.dust.p.frag).max() == 1.0


def test_attach_refuses_dustpys_default_monomer_density():
    s = small_disk(rho=1.67, Nr=4)
    with pytest.raises(ValueError, match="rhoMonomer = 2.65"):
        sd.attach(s)


def test_example_runs(tmp_path):
    """examples/dustpy/run.py --quick (to 1e3 yr): the pictures and numbers are written, and the
    recipe runs keep the dust mass of every annulus."""
    import json
    import os
    import subprocess
    import sys
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "examples", "dustpy", "run.py")
    r = subprocess.run([sys.executable, script, str(tmp_path), "--quick"], capture_output=True, text=True,
                       env={**os.environ, "MPLBACKEND": "Agg"}, timeout=240)
    assert r.returncode == 0, r.stderr[-2000:]
    for f in ("sizes.png", "summary.png", "summary.json", "sizes.npz"):
        assert (tmp_path / f).stat().st_size > 0, f
    s = json.loads((tmp_path / "summary.json").read_text())
    assert [run["label"] for run in s["runs"]][1:] == ["recipe, fluffy phi = 0.12", "recipe, compact phi = 0.25"]
    for run in s["runs"][1:]:
        assert max(abs(x) for x in run["mass_change"]) < 1e-10
        assert run["per_pair_mass_balance_max"] < 1e-12
