"""scripts/reproduction_plots.py pieces that the end-to-end test (analysis.reproduction_plots) cannot
single out."""
import importlib.util
import os

import pytest

SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
pytest.importorskip("matplotlib")


def load_script():
    spec = importlib.util.spec_from_file_location("reproduction_plots",
                                                  os.path.join(SOURCE, "scripts", "reproduction_plots.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_distro_baver_draws_a_distribution_in_one_bin(tmp_path):
    # Hit-and-stick: all the mass in one fragment, F(m) one bin. It was left out of the figure.
    rp = load_script()
    N = 2000
    pt = {"phi_axis": 0.3, "class": "BPCA", "mass_ratio": 1.0, "E_over_N_Ebr": rp.DISTRO_ENERGIES[0],
          "F_m_over_m0": [float(N)], "F": [1.0], "q": 0.0, "q_fitted": False, "M_r": 0.0, "M_G": 1.0,
          "sigma_G": 0.0, "interval_complete": True}
    n_ours, n_seed = rp.distro_figure(str(tmp_path / "d.png"), {}, [pt], {("BPCA", 1.0): N})
    assert n_ours == 1 and n_seed == 0
    e = rp.log_edges([float(N)], 5)
    assert len(e) == 2 and e[0] < N < e[1]
    assert e[1] / e[0] == pytest.approx(10 ** 0.2)
