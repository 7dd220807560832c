"""sand.recipe: the collision recipe of Paszun & Dominik 2009 on numpy arrays (cgs: g, cm/s).

Recipe(material='quartz', tables=None) evaluates the recipe (evaluate, bin_masses, kernel,
sample, sample_many, validity); read_table / write_table read and write 'sand-recipe-table 1'
files; log_grid_edges gives the bin edges of a log mass grid; table_dir(name) finds a shipped
table set by name ('seed', 'sand-n1000') or checks a directory. See docs/recipe.md.

What this layer adds to the compiled bindings (the same as the older module `sand_recipe`):
tables by name, a validity report per axis (energy, filling factor, size, mass ratio: the
compiled `in_domain` knows only the table rectangle), masses below one monomer on request
(`below_monomer='monomer'`), kernels for DustPy-shaped (Nr, n, n) velocities, and sampling of
many collisions in one call.
"""
from __future__ import annotations

import os as _os
import tempfile as _tempfile
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as _np

from . import _sand
from ._errors import Error, PathLike, need_file as _need_file
from ._sand import recipe as _r

#: Numbers, numpy arrays, or strings with a unit ('1e-9g', '3m/s'), broadcast like numpy.
ArrayLike = Any


def write_table(path: PathLike, quantity: str, row_axis: str, rows: ArrayLike, cols: ArrayLike, values: ArrayLike,
                meta: Optional[Dict[str, Any]] = None, row_scale: str = "log", col_axis: str = "phi_ini",
                col_scale: str = "linear", unit: str = "1") -> None:
    """Write a 'sand-recipe-table 1' file (checked as read_table checks it): values[i, j] at
    rows[i] (an energy axis, e.g. E_over_N_Ebr) and cols[j] (phi_ini); meta: header keys."""
    _r.write_table(_os.fspath(path), quantity, row_axis, _np.asarray(rows, dtype=float), _np.asarray(cols, dtype=float),
                   _np.asarray(values, dtype=float), {} if meta is None else dict(meta), row_scale, col_axis,
                   col_scale, unit)


def read_table(path: PathLike) -> Dict[str, Any]:
    """A 'sand-recipe-table 1' file as a dict (rows, cols, values, axes, tolerances); raises
    sand.MissingFileError (a FileNotFoundError) if there is no such file, sand.Error if it is
    malformed."""
    return _r.read_table(_need_file(path, "recipe table"))


def log_grid_edges(centres: ArrayLike) -> _np.ndarray:
    """The bin edges (numpy array, one more than the centres) of log-spaced bin centres [g]."""
    c = _np.asarray(centres, dtype=float).ravel()
    return _np.asarray(_r.log_grid_edges(c.tolist()), dtype=float)


def _q(x: ArrayLike, dimension: str, name: str) -> ArrayLike:
    """x in cgs: numbers and arrays pass through; a string, or a list of them, may carry a unit
    ('1m/s', '1e-9g') as on the command line."""
    if isinstance(x, str):
        return _sand.parse_quantity(x, dimension, name)
    if isinstance(x, (list, tuple)) and any(isinstance(e, str) for e in _np.ravel(_np.asarray(x, dtype=object))):
        a = _np.asarray(x, dtype=object)
        return _np.array([_q(e, dimension, name) for e in a.ravel()], dtype=float).reshape(a.shape)
    return x


def _inputs(m1, m2, phi1, phi2, v):
    return (_q(m1, "mass", "m1"), _q(m2, "mass", "m2"), _q(phi1, "dimensionless", "phi1"),
            _q(phi2, "dimensionless", "phi2"), _q(v, "velocity", "v"))


def _scalar_shape(out, args):
    """Scalar inputs give 0-d arrays (the compiled call returns shape (1,)), as numpy does."""
    if all(_np.ndim(a) == 0 for a in args):
        return {k: (_np.asarray(x).reshape(()) if _np.size(x) == 1 else x) for k, x in out.items()}
    return out

BRANCHES = _r.BRANCHES
TABLE_NAMES = _r.TABLE_NAMES
QUANTITIES = _r.QUANTITIES  # the registry of outcome quantities (name, unit, axis, description, seed)
RecipeError = _r.RecipeError

#: Table sets shipped with sand, by name: the seed's printed tables (with sand's quartz tables over
#: the mass ratio in its mass-ratio/ folder, which the default branch rule takes first; branch="seed"
#: for the seed's alone), sand's own N = 1000 ones (the first pass) and sand's with the paper's
#: classes (docs/reproduction.md).
TABLE_SETS = {"seed": "", "sand-n1000": "sand-n1000", "sand-classes": "sand-classes"}

#: Monomers in the larger aggregate of the collisions behind each shipped table set; used by
#: validity() for the size axis. sand-classes: 200-monomer pairs in the global branch (its
#: local targets have 1000).
TABLE_SIZES = {"seed": 1000, "sand-n1000": 1000, "sand-classes": 200}


def _seed_dir() -> str:
    """The seed's table folder: $SAND_RECIPE_TABLES, the installed copy, or the source tree's."""
    env = _os.environ.get("SAND_RECIPE_TABLES")
    if env:
        return env
    here = _os.path.dirname(_os.path.realpath(__file__))
    for up in (here, *(_os.path.join(here, *[".."] * k) for k in range(1, 5))):
        d = _os.path.normpath(_os.path.join(up, "data", "recipe"))
        if _os.path.isfile(_os.path.join(d, "global_q.csv")):
            return d
    raise Error("tables: cannot find the shipped recipe tables (set SAND_RECIPE_TABLES)")


def table_dir(tables: Optional[PathLike] = None) -> str:
    """The folder of a table set: None or 'seed' -> the seed's tables, 'sand-n1000' or
    'sand-classes' -> sand's own (data/recipe/<name>), anything else must be a folder holding the
    seven tables.
    Raises sand.Error naming the problem."""
    if tables is None or tables == "" or tables == "seed":
        return _seed_dir()
    tables = _os.fspath(tables)
    if tables in TABLE_SETS:
        d = _os.path.join(_seed_dir(), TABLE_SETS[tables])
    else:
        d = tables
    if not _os.path.isdir(d):
        raise Error(f"tables: {tables!r} is neither a shipped set ({', '.join(TABLE_SETS)}) nor a folder")
    missing = [n for n in TABLE_NAMES if not _os.path.isfile(_os.path.join(d, n + ".csv"))]
    if missing:
        raise Error(f"tables: folder {d} lacks {', '.join(m + '.csv' for m in missing)}")
    return d


def _material_spec(material, monomer_radius):
    """A material spec the compiled Recipe takes ('quartz', 'ice', a .toml path), writing a
    temporary TOML when the monomer radius is changed or a sand.Material is given."""
    from ._sand import Material
    if isinstance(material, str):
        mat = Material.resolve(material)  # a missing file or an unknown name says so here
        if monomer_radius is None:
            return material, None
    elif isinstance(material, Material):
        mat = material
    else:
        raise Error(f"material: expected 'quartz', 'ice', a .toml path or a sand.Material, got {material!r}")
    if monomer_radius is not None:
        r0 = float(_q(monomer_radius, "length", "monomer_radius"))
        if not _np.isfinite(r0) or r0 <= 0:
            raise Error(f"monomer_radius must be a finite radius > 0 cm, got {monomer_radius!r}")
        mat.radius = r0
    mat.validate()
    f = _tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False)
    with f:
        f.write(f'name = "{mat.name}"\nradius = {mat.radius!r}\ndensity = {mat.density!r}\n'
                f"surface_energy = {mat.surface_energy!r}\nyoungs_modulus = {mat.youngs_modulus!r}\n"
                f"poisson_ratio = {mat.poisson_ratio!r}\nxi_crit = {mat.xi_crit!r}\n")
    return f.name, mat


class Recipe(_r.Recipe):
    """The recipe for one material and table set.

    material: 'quartz' (the seed's), 'ice', a material .toml file or a sand.Material;
    tables: None / 'seed' (the seed's tables), 'sand-n1000' (sand's own), or a folder;
    monomer_radius [cm]: replaces the material's r0 (m0, E_roll, E_br follow);
    size_monomers: monomers in the larger aggregate of the collisions the tables come from
    (default: 1000 for the shipped sets; required for a folder, else the size axis is not
    checked); size_factor: validity() flags a larger aggregate outside
    [size_monomers / size_factor, size_monomers * size_factor] as size-extrapolated;
    branch: 'auto' (default: the tables over the mass ratio in TABLES/mass-ratio where they
    cover m_small/m_large, branch 3 'mass-ratio'; the seed's rule elsewhere) or 'seed' (the
    seed's hit-and-stick / local / global rule always).
    """

    tables_name: str
    tables_dir: str
    size_monomers: Optional[int]
    size_factor: float

    def __init__(self, material: Any = "quartz", tables: Optional[PathLike] = None,
                 monomer_radius: Optional[Union[float, str]] = None, size_monomers: Optional[int] = None,
                 size_factor: float = 2.0, branch: str = "auto") -> None:
        spec, mat = _material_spec(material, monomer_radius)
        d = table_dir(tables)
        try:
            super().__init__(spec, d, branch)
        finally:
            if mat is not None:
                _os.unlink(spec)
        self.tables_name = tables if isinstance(tables, str) and tables in TABLE_SETS else (
            "seed" if tables in (None, "") else _os.fspath(tables))
        self.tables_dir = d
        if size_monomers is None:
            size_monomers = TABLE_SIZES.get(self.tables_name)
        self.size_monomers = size_monomers
        if not (float(size_factor) >= 1.0):
            raise Error(f"size_factor must be >= 1, got {size_factor!r}")
        self.size_factor = float(size_factor)
        self._axes = None

    # --- masses below one monomer ------------------------------------------------------------

    def _masses(self, m1, m2, below_monomer):
        """The masses to evaluate: unchanged ('error', the compiled check refuses them) or
        raised to one monomer ('monomer'); returns (m1, m2, mask of raised elements)."""
        if below_monomer == "error":
            return m1, m2, None
        if below_monomer != "monomer":
            raise Error(f"below_monomer must be 'error' or 'monomer', got {below_monomer!r}")
        m1 = _np.asarray(m1, dtype=float)
        m2 = _np.asarray(m2, dtype=float)
        low = (m1 < self.m0) | (m2 < self.m0)
        return _np.maximum(m1, self.m0), _np.maximum(m2, self.m0), low

    def evaluate(self, m1: ArrayLike, m2: ArrayLike, phi1: ArrayLike, phi2: ArrayLike, v: ArrayLike,
                 below_monomer: str = "error") -> Dict[str, _np.ndarray]:
        """The recipe for each collision (inputs broadcast like numpy): dict of arrays (see
        docs/recipe.md). below_monomer='monomer' evaluates a mass below one monomer as one
        monomer and adds the key 'below_monomer' (True where a mass was raised). Scalars in give
        0-d arrays out; a string may carry a unit ('1e-9g', '3m/s')."""
        args = _inputs(m1, m2, phi1, phi2, v)
        m1, m2, phi1, phi2, v = args
        a, b, low = self._masses(m1, m2, below_monomer)
        out = super().evaluate(a, b, phi1, phi2, v)
        if low is not None:
            out["below_monomer"] = _np.broadcast_to(low, out["E"].shape).copy()
        return _scalar_shape(out, args)

    def bin_masses(self, m1: ArrayLike, m2: ArrayLike, phi1: ArrayLike, phi2: ArrayLike, v: ArrayLike,
                   edges: ArrayLike, below_monomer: str = "error") -> _np.ndarray:
        """Mass [g] of each outcome in each bin between edges, shape (..., len(edges)-1).
        Memory is 8 bytes x collisions x bins (DustPy's 120 bins at 20 cells: 20 x 120^2 x 120
        x 8 = 276 MB): for whole disks use sand.dustpy's compact mapping instead."""
        m1, m2, phi1, phi2, v = _inputs(m1, m2, phi1, phi2, v)
        a, b, low = self._masses(m1, m2, below_monomer)
        return super().bin_masses(a, b, phi1, phi2, v, _np.asarray(edges, dtype=float))

    def kernel(self, m_grid: ArrayLike, phi: ArrayLike, v: ArrayLike,
               below_monomer: str = "error") -> Tuple[_np.ndarray, _np.ndarray, _np.ndarray]:
        """(K, branch, in_domain) on log-spaced bin centres m_grid; phi scalar or one per bin,
        v scalar or (n, n) [cm/s]. A DustPy-shaped v (Nr, n, n) (with phi scalar, (n,) or
        (Nr, n)) gives K (Nr, n, n, n), branch and in_domain (Nr, n, n). below_monomer='monomer'
        evaluates bins below one monomer mass as monomers (their mass stays their own)."""
        m_grid = _np.asarray(_q(m_grid, "mass", "m_grid"), dtype=float)
        v = _np.asarray(_q(v, "velocity", "v"), dtype=float)
        phi = _np.asarray(_q(phi, "dimensionless", "phi"), dtype=float)
        m_eval = m_grid
        if below_monomer == "monomer":
            m_eval = _np.maximum(m_grid, self.m0)
        elif below_monomer != "error":
            raise Error(f"below_monomer must be 'error' or 'monomer', got {below_monomer!r}")
        if v.ndim == 3:
            n = m_grid.size
            if v.shape[1:] != (n, n):
                raise Error(f"v must have shape (Nr, {n}, {n}), got {v.shape}")
            phis = _np.broadcast_to(phi if phi.ndim == 2 else phi.reshape(1, -1) if phi.ndim == 1 else phi,
                                    (v.shape[0], n) if phi.ndim else ())
            out = [self._kernel_one(m_grid, m_eval, phis[r] if phi.ndim else phi, v[r]) for r in range(v.shape[0])]
            return tuple(_np.stack(x) for x in zip(*out))
        return self._kernel_one(m_grid, m_eval, phi, v)

    def _kernel_one(self, m_grid, m_eval, phi, v):
        if m_eval is m_grid:
            return super().kernel(m_grid, phi, v)
        # evaluate at the raised masses, bin on the true grid (K[i, j] holds m_eval_i + m_eval_j;
        # rescale to m_i + m_j so the kernel keeps the pair's own mass)
        n = m_grid.size
        edges = log_grid_edges(m_grid)
        phi_b = _np.broadcast_to(phi, (n,)) if _np.ndim(phi) <= 1 else phi
        M1, M2 = _np.meshgrid(m_eval, m_eval, indexing="ij")
        P1, P2 = _np.meshgrid(phi_b, phi_b, indexing="ij")
        out = super().evaluate(M1, M2, P1, P2, v)
        K = super().bin_masses(M1, M2, P1, P2, v, _np.asarray(edges))
        true = m_grid[:, None] + m_grid[None, :]
        K *= (true / (M1 + M2))[..., None]
        return K, out["branch"], out["in_domain"]

    # --- validity ----------------------------------------------------------------------------

    def _table_axes(self):
        """The axes of every table this recipe reads: the seven seed-branch tables by name, and
        the tables over the mass ratio (when the rule uses them) as 'mass-ratio/<quantity>'."""
        if self._axes is None:
            self._axes = {n: read_table(_os.path.join(self.tables_dir, n + ".csv")) for n in TABLE_NAMES}
            if self.mass_ratio_range is not None:
                d = _os.path.join(self.tables_dir, "mass-ratio")
                for q in QUANTITIES:
                    path = _os.path.join(d, q["name"] + ".csv")
                    if _os.path.isfile(path):
                        self._axes["mass-ratio/" + q["name"]] = read_table(path)
        return self._axes

    def validity(self, m1: ArrayLike, m2: ArrayLike, phi1: ArrayLike, phi2: ArrayLike, v: ArrayLike,
                 below_monomer: str = "error") -> Dict[str, _np.ndarray]:
        """Which axis of the recipe each collision leaves (inputs broadcast like numpy).

        Returns a dict of bool arrays, True where the collision is outside the tables on that
        axis (the compiled recipe clamps to the table edge there): 'energy_low', 'energy_high'
        (the scaled energies of the branch's tables), 'phi_low', 'phi_high' (<phi>_m against
        phi_ini, e.g. DustPy's default fill of 1 against the seed's 0.122-0.251; in the mass-ratio
        branch against its tables' E/(N_mu E_br) and phi_ini), 'size'
        (the larger aggregate outside [size_monomers/size_factor, size_monomers*size_factor]
        monomers; the compiled in_domain never checks size), 'below_monomer' (a mass raised to
        one monomer), 'any' (any of these), plus 'in_domain' (the compiled flag) and 'branch'.
        Hit-and-stick uses no table: only 'size' and 'below_monomer' can be set there."""
        args = _inputs(m1, m2, phi1, phi2, v)
        m1, m2, phi1, phi2, v = args
        a, b, low = self._masses(m1, m2, below_monomer)
        out = super().evaluate(a, b, phi1, phi2, v)
        shape = out["E"].shape
        br = out["branch"]
        tabs = self._table_axes()
        f = {k: _np.zeros(shape, bool) for k in ("energy_low", "energy_high", "phi_low", "phi_high")}
        used = {BRANCHES.index("global"): ("global_q", "global_M_r", "global_M_G", "global_sigma_G", "global_phi_ratio"),
                BRANCHES.index("local"): ("local_ejected_mass", "local_phi_ratio"),
                BRANCHES.index("mass-ratio"): tuple(n for n in tabs if n.startswith("mass-ratio/"))}
        phi_m = out["phi_mean"]
        for code, names in used.items():
            sel = br == code
            for n in names:
                t = tabs[n]
                x = out[t["row_axis"]]
                tol = t["row_tolerance"]
                f["energy_low"] |= sel & (x < t["rows"][0] * (1 - tol))
                f["energy_high"] |= sel & (x > t["rows"][-1] * (1 + tol))
                f["phi_low"] |= sel & (phi_m < t["cols"][0])
                f["phi_high"] |= sel & (phi_m > t["cols"][-1])
        if self.size_monomers:
            n_large = _np.maximum(_np.asarray(a, float), _np.asarray(b, float)) / self.m0
            n_large = _np.broadcast_to(n_large, shape)
            f["size"] = (n_large < self.size_monomers / self.size_factor) | (n_large > self.size_monomers * self.size_factor)
        else:
            f["size"] = _np.zeros(shape, bool)
        f["below_monomer"] = _np.zeros(shape, bool) if low is None else _np.broadcast_to(low, shape).copy()
        anyf = _np.zeros(shape, bool)
        for k in list(f):
            anyf |= f[k]
        f["any"] = anyf
        f["in_domain"] = out["in_domain"]
        f["branch"] = br
        return _scalar_shape(f, args)

    def validity_summary(self, flags: Dict[str, _np.ndarray], weights: Optional[ArrayLike] = None) -> str:
        """One line per axis: the share of collisions (or of `weights`, e.g. collision rates)
        flagged on it, from a validity() dict."""
        w = _np.ones(flags["any"].shape) if weights is None else _np.broadcast_to(_np.asarray(weights, float), flags["any"].shape)
        tot = w.sum()
        lines = []
        for k in ("energy_low", "energy_high", "phi_low", "phi_high", "size", "below_monomer", "any"):
            share = (w * flags[k]).sum() / tot if tot > 0 else 0.0
            lines.append(f"{k:14s} {100 * share:6.2f} %")
        return "\n".join(lines)

    # --- sampling ----------------------------------------------------------------------------

    def sample(self, m1: Union[float, str], m2: Union[float, str], phi1: Union[float, str], phi2: Union[float, str],
               v: Union[float, str], seed: int = 1) -> Dict[str, Any]:
        """Fragments of one collision (scalars; a string may carry a unit): dict with monomers,
        phi, component and branch."""
        return super().sample(*_inputs(m1, m2, phi1, phi2, v), seed=seed)

    def sample_many(self, m1: ArrayLike, m2: ArrayLike, phi1: ArrayLike, phi2: ArrayLike, v: ArrayLike,
                    seed: int = 1) -> Dict[str, _np.ndarray]:
        """Fragments of many collisions in one call (inputs broadcast like numpy; collision k
        uses seed + k, so each is reproducible on its own). Returns a dict of flat arrays:
        collision (index into the flattened inputs), monomers, phi, component, and branch
        (one per collision). One compiled loop with the GIL released."""
        m1, m2, phi1, phi2, v = _inputs(m1, m2, phi1, phi2, v)
        if hasattr(_r.Recipe, "sample_many"):
            return super().sample_many(m1, m2, phi1, phi2, v, int(seed))
        # a module built before the compiled sample_many: the same, one collision at a time
        arrs = _np.broadcast_arrays(*(_np.asarray(x, float) for x in (m1, m2, phi1, phi2, v)))
        flat = [x.ravel() for x in arrs]
        coll, mono, ph, comp, br = [], [], [], [], []
        for k in range(flat[0].size):
            f = self.sample(*(float(x[k]) for x in flat), seed=int(seed) + k)
            coll.append(_np.full(f["monomers"].size, k, dtype=_np.int64))
            mono.append(f["monomers"])
            ph.append(f["phi"])
            comp.append(f["component"])
            br.append(BRANCHES.index(f["branch"]))
        cat = lambda xs, dt: _np.concatenate(xs) if xs else _np.zeros(0, dt)
        return {"collision": cat(coll, _np.int64), "monomers": cat(mono, _np.int64), "phi": cat(ph, float),
                "component": cat(comp, _np.int8), "branch": _np.array(br, dtype=_np.int8).reshape(arrs[0].shape)}


__all__ = ["Recipe", "read_table", "write_table", "log_grid_edges", "table_dir", "BRANCHES", "TABLE_NAMES", "QUANTITIES",
           "TABLE_SETS", "RecipeError"]
