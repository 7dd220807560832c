"""sand: grain-by-grain collisions of dust aggregates and the collision recipe, from Python.

The whole pipeline of the ``sand`` program on numpy arrays (docs/python.md):

    materials        Material, contact_models(), parse_contact_model(), model_energies()
    validations      validate(), validation_names()
    aggregates       Aggregate, generate(), read_xyz(), write_xyz(), measure(), render(),
                     to_ase(), from_ase()
    collisions       collide()
    studies          sweep(), analyse() (and the recipe tables it writes), growth()
    the recipe       sand.recipe (Recipe, read_table, write_table, log_grid_edges)

Units are cgs everywhere (cm, g, s, erg, cm/s); an argument given as a string may carry a unit
("1m/s", "0.6um"), as on the command line. Keys and defaults are the command line's (`n`,
`r_sigma`; sweep's jobs and errors file). Every error is a sand.Error (a ValueError) naming the
argument; a missing input file raises sand.MissingFileError (also a FileNotFoundError), a sweep
with failed collisions sand.SweepError. Importing the package changes nothing outside it (no
environment variables, no working folder).
"""
from __future__ import annotations

import math as _math
import os as _os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as _np

from . import _sand
from ._sand import Error, Material, parse_contact_model, generator_methods, program_info, have_hdf5, validation_names
from ._sand import read_record
from ._aggregate import Aggregate, to_ase, from_ase, check_radius as _check_radius
from ._errors import MissingFileError, SweepError, PathLike, need_file as _need_file
from . import recipe

__all__ = [
    "Error", "MissingFileError", "SweepError", "Material", "contact_models", "parse_contact_model", "model_energies",
    "validate", "validation_names", "generator_methods", "program_info", "Aggregate", "generate", "read_xyz",
    "write_xyz", "measure", "render", "to_ase", "from_ase", "collide", "read_record", "sweep", "analyse", "growth",
    "recipe", "quantity", "have_hdf5",
]

__version__: str = program_info().get("version", "unknown")

#: What the aggregate arguments take: a sand.Aggregate, an ase.Atoms, an (N, 3) array [cm] or a file.
AggregateLike = Any

# Material.from_toml (compiled) says a missing file as Python does, too.
_from_toml = Material.from_toml
def _material_from_toml(path: PathLike) -> Material:
    return _from_toml(_need_file(path, "material file"))


_material_from_toml.__doc__ = _from_toml.__doc__
Material.from_toml = staticmethod(_material_from_toml)
# Material.resolve (compiled, the one reading of a material argument: a preset name or a TOML
# file) says a missing file as Python does too; an unknown name keeps the compiled message.
_resolve = Material.resolve
def _material_resolve(spec: PathLike) -> Material:
    spec = _os.fspath(spec)
    if spec not in Material.presets() and (spec.endswith(".toml") or _os.sep in spec):
        _need_file(spec, "material file")
    return _resolve(spec)


_material_resolve.__doc__ = _resolve.__doc__
Material.resolve = staticmethod(_material_resolve)


# --- helpers ---------------------------------------------------------------------------------

def quantity(value: Union[float, str], dimension: str, name: str = "value") -> float:
    """A number in cgs from a number or a string with an optional unit ('1m/s', '0.6um').

    dimension: length, velocity, mass, time, energy, pressure, surface_energy, density or
    dimensionless. Raises sand.Error naming `name` for a non-finite or malformed value."""
    if isinstance(value, str):
        return _sand.parse_quantity(value, dimension, name)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise Error(f"{name}: expected a number or a string with a unit, got {value!r}") from None
    if not _math.isfinite(x):
        raise Error(f"{name}: must be finite, got {x}")
    return x


def _positive(value: Union[float, str], dimension: str, name: str, allow_zero: bool = False) -> float:
    x = quantity(value, dimension, name)
    if x < 0 or (x == 0 and not allow_zero):
        raise Error(f"{name}: must be {'>= 0' if allow_zero else 'positive'}, got {x}")
    return x


def _count(value: Any, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, _np.integer)):
        raise Error(f"{name}: expected an integer, got {value!r}")
    if value < minimum:
        raise Error(f"{name}: must be at least {minimum}, got {value}")
    return int(value)


def _text(value: Any, name: str) -> str:
    if not isinstance(value, str):
        raise Error(f"{name}: expected a string, got {value!r}")
    return value


def _material(material: Union[str, PathLike, Material]) -> Material:
    if isinstance(material, Material):
        material.validate()
        return material
    if isinstance(material, (str, _os.PathLike)):
        return Material.resolve(material)
    raise Error(f"material: expected a preset ({', '.join(Material.presets())}), a material TOML file or a "
                f"sand.Material, got {material!r}")


def _positions(x: AggregateLike, name: str) -> Tuple[_np.ndarray, Optional[float], Dict[str, Any]]:
    """(positions, radius-or-None, info) from an Aggregate, an ase.Atoms, an XYZ file or an
    (N, 3) array (checked by the compiled module)."""
    if isinstance(x, Aggregate):
        return x.positions, x.radius, x.info
    if isinstance(x, (str, _os.PathLike)):
        agg = read_xyz(x)
        return agg.positions, agg.radius, agg.info
    if type(x).__name__ == "Atoms" and hasattr(x, "get_positions"):
        agg = from_ase(x)
        return agg.positions, agg.radius, agg.info
    return _sand.positions(x, name), None, {}


class _Keys(dict):
    """A result dict whose keys are the command line's; an older key (N, R_sigma, ...) says its
    new name in the KeyError."""

    def __init__(self, d: Dict[str, Any], renamed: Dict[str, str], where: str) -> None:
        super().__init__(d)
        self._renamed, self._where = renamed, where

    def __missing__(self, key: Any) -> Any:
        if key in self._renamed:
            raise KeyError(f"{key!r}: the key is now {self._renamed[key]!r}, as {self._where} names it")
        raise KeyError(key)


_MEASURE_RENAMED = {"N": "n", "R_sigma": "r_sigma", "R_out": "r_out", "R_g": "r_g"}
_ENERGIES_RENAMED = {"first_contact": "first_contact_energy", "break_extra": "break_extra_energy"}


# --- materials, contact models, validations ---------------------------------------------------

def contact_models() -> List[Dict[str, Any]]:
    """The contact-model presets (`sand collide --model NAME`, docs/contact-models.md).

    Returns a list of dicts with keys name, summary and default (True for the preset that the
    alias 'pd09' names). Which extra losses a run charges beyond the JKR hysteresis and the
    rolling / sliding / twisting friction."""
    return _sand.contact_models()


def model_energies(model: str, material: Union[str, PathLike, Material] = "quartz") -> Dict[str, Any]:
    """The energies a contact-model preset charges for a material [erg]: a dict under the keys
    of a collision record's 'model': first_contact_energy, every_contact (whether it is charged
    at every contact formation), break_extra_energy and units."""
    return _Keys(_sand.model_energies(_text(model, "model"), _material(material)), _ENERGIES_RENAMED,
                 "a collision record's 'model'")


def validate(names: Union[str, Sequence[str]] = "all", model: str = "pd09",
             material: Union[str, PathLike, Material] = "quartz", dt_fraction: float = 0.1, threads: int = 2,
             seed: int = 1, energy_steps: int = 100000, break_cost: Optional[float] = None,
             first_contact: Optional[str] = None) -> List[Dict[str, Any]]:
    """Run the engine's physics validations (`sand validate NAMES --json`, the same code).

    names          a validation (sand.validation_names(): jkr, sticking, rolling, breaking,
                   energy, momentum, threads, models), a list of them, or 'all'
    model          the contact-model preset checked (default pd09; 'models' checks every preset)
    break_cost     with model='break-cost': its beta in [0, 1]
    first_contact  with model='break-cost': 'every' (default) or 'once'
    material       'quartz' | 'ice' | a material .toml file | a sand.Material
    dt_fraction    time step as a fraction of t_c
    threads        threads: the thread count compared with 1
    seed           seed of the test clusters
    energy_steps   energy: steps of the drift run

    Returns a list with one dict per checked quantity, as the command's JSON: name, measured,
    expected, unit, tolerance, absolute, pass, extra, program, material, inputs. A failed check
    is a dict with pass False (the command exits 1 then): look at every 'pass'."""
    if isinstance(names, str):
        names = [names]
    names = [_text(n, "names") for n in names]
    bc = -1.0 if break_cost is None else quantity(break_cost, "dimensionless", "break_cost")
    return _sand.validate(names, _text(model, "model"), bc, "" if first_contact is None else _text(first_contact, "first_contact"),
                          _material(material), quantity(dt_fraction, "dimensionless", "dt_fraction"),
                          _count(threads, "threads", 1), _count(seed, "seed", 0), _count(energy_steps, "energy_steps", 1))


# --- aggregates ------------------------------------------------------------------------------

def generate(method: str = "tpca", n: int = 100, seed: int = 1, df: float = 2.0, kf: float = 1.6,
             radius: Union[float, str] = 6e-5, target_phi: float = 0.25, rg_convention: str = "point-mass") -> Aggregate:
    """Generate an aggregate (`sand generate`), reproducible from the seed.

    method   tpca (tunable PCA, df and kf), pca (= bpca), bcca, bam1, bam2, compact, ...
             (sand.generator_methods() lists them)
    n        number of monomers
    seed     random seed (integer >= 0)
    df, kf   fractal dimension and prefactor (tpca): N = kf (R_g / a)^df
    radius   monomer radius a [cm] (or a string with a unit, '0.6um'); default 0.6 um
    target_phi   compact: the phi_sigma the D_f bisection aims at
    rg_convention  tpca: 'point-mass' (default) or 'filippov'

    Returns a sand.Aggregate (positions (N, 3) float64 [cm], radius [cm], info dict)."""
    n = _count(n, "n", 1)
    seed = _count(seed, "seed", 0)
    df = quantity(df, "dimensionless", "df")
    kf = quantity(kf, "dimensionless", "kf")
    r = _positive(radius, "length", "radius")
    pos, r, info = _sand.generate(_text(method, "method"), n, seed, df, kf, r,
                                  quantity(target_phi, "dimensionless", "target_phi"), _text(rg_convention, "rg_convention"))
    return Aggregate(pos, r, info)


def read_xyz(path: PathLike) -> Aggregate:
    """Read an extended-XYZ aggregate (docs/file-format.md) into a sand.Aggregate.

    Raises sand.MissingFileError (a FileNotFoundError) if there is no such file, sand.Error
    "FILE:LINE: reason" on malformed input (wrong columns, NaN, negative radius, zero or
    overlapping monomers)."""
    pos, r, info = _sand.read_xyz(_need_file(path, "aggregate file"))
    return Aggregate(pos, r, info)


def _with_radius(aggregate: AggregateLike, radius: Optional[Union[float, str]], name: str = "aggregate"):
    pos, r, info = _positions(aggregate, name)
    if radius is not None:
        r = _positive(radius, "length", "radius")
    if r is None:
        raise Error("radius: give the monomer radius [cm] with a bare positions array")
    return pos, r, info


def write_xyz(path: PathLike, aggregate: AggregateLike, radius: Optional[Union[float, str]] = None) -> None:
    """Write an aggregate (a sand.Aggregate, ase.Atoms or an (N, 3) array in cm with `radius`
    [cm]) as extended XYZ (OVITO reads it)."""
    pos, r, info = _with_radius(aggregate, radius)
    _sand.write_xyz(_os.fspath(path), pos, r, info)


def measure(aggregate: AggregateLike, radius: Optional[Union[float, str]] = None, orientations: int = 256,
            area: str = "exact", pixel_size: float = 0.0, seed: int = 1) -> Dict[str, Any]:
    """Structure measures of an aggregate (`sand measure`).

    aggregate     a sand.Aggregate, ase.Atoms, an extended-XYZ file or an (N, 3) float64 array
                  of monomer centres [cm]
    radius        monomer radius [cm]; needed with a bare array (default: the aggregate's)
    orientations  directions of the orientation average of the projected area sigma
    area          'exact' (union of discs) or 'pixel' (the seed-like convention)
    pixel_size    pixel side [monomer radii], pixel method only; 0 = default (0.5)
    seed          seed of the random rotation of the directions

    Returns a dict under the keys of `sand measure --json`: n, phi_sigma = n (a / r_sigma)^3,
    r_sigma = sqrt(sigma / pi) [cm], r_out (enclosing sphere about the centre of mass) [cm],
    r_g (radius of gyration of the centres) [cm], coordination (mean touching neighbours),
    sigma and sigma_spread [cm^2], contacts, components, monomer_radius [cm], area_method,
    orientations, pixel_size [cm], units."""
    pos, r, _ = _with_radius(aggregate, radius)
    return _Keys(_sand.measure(pos, r, _count(orientations, "orientations", 1), _text(area, "area"),
                               quantity(pixel_size, "dimensionless", "pixel_size"), _count(seed, "seed", 0)),
                 _MEASURE_RENAMED, "`sand measure --json`")


def _vectors(v: Any, name: str) -> List[Tuple[float, float, float]]:
    try:
        a = _np.asarray(v, dtype=_np.float64)
    except (TypeError, ValueError):
        raise Error(f"{name}: expected a direction (x, y, z) or one per aggregate, got {v!r}") from None
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != 3 or not _np.isfinite(a).all():
        raise Error(f"{name}: expected a direction (x, y, z) or one per aggregate, got {v!r}")
    return [tuple(float(x) for x in row) for row in a]


def render(aggregates: Union[AggregateLike, Sequence[AggregateLike]], output: PathLike,
           radius: Optional[Union[float, str]] = None, size: int = 800, height: Optional[int] = None,
           view: Any = None, up: Any = (0.0, 1.0, 0.0), circles: bool = False, annotate: bool = False,
           captions: Union[None, str, Sequence[str]] = None, title: str = "", colour_by: str = "none",
           labels: Any = None, scale_bar: bool = True, scale_bar_um: float = 0.0, transparent: bool = False,
           columns: int = 0, common_scale: bool = False, orientations: int = 256, area: str = "exact",
           seed: int = 1) -> Dict[str, Any]:
    """Draw aggregates as shaded spheres into a PNG (`sand render`); several make panels.

    aggregates    one aggregate (a sand.Aggregate, ase.Atoms, an extended-XYZ file or an (N, 3)
                  array [cm] with `radius`) or a list of them (one panel each)
    output        the PNG to write
    size, height  picture (panel) width and height [px] (height default: size), 16..16384
    view          direction the viewer looks along, (x, y, z) (default (0, 0, -1)), or one per
                  aggregate; up: the screen-up direction
    circles       draw the r_out (black) and r_sigma (grey) circles
    annotate      add the measured phi_sigma to the caption
    captions      a caption, or one per aggregate (markup: _{sub} ^{sup} \\phi \\sigma ...)
    title         title above the panels
    colour_by     'none' or 'components' (touching groups); labels: an int array per aggregate
                  (one label per monomer, e.g. a collision's 'fragment'), or None
    scale_bar     draw the scale bar; scale_bar_um its length [um] (0 = automatic)
    transparent   transparent background
    columns       panels per row (0: all in one row); common_scale: one scale for all panels
    orientations, area, seed  the measure for the circles and the annotation (sand measure)

    Returns what was drawn as `sand render --json` does (output, inputs with n,
    monomer_radius, view, and r_out, r_sigma, phi_sigma when measured, size_px, units)."""
    many = isinstance(aggregates, (list, tuple))
    items = list(aggregates) if many else [aggregates]
    if not items:
        raise Error("aggregates: give at least one aggregate")
    aggs = []
    for k, x in enumerate(items):
        pos, r, _ = _with_radius(x, radius, f"aggregates[{k}]" if many else "aggregates")
        aggs.append((pos, r, _os.fspath(x) if isinstance(x, (str, _os.PathLike)) else None))
    if isinstance(captions, str):
        captions = [captions]
    caps = [_text(c, "captions") for c in (captions or [])]
    if labels is None:
        labs: List[Any] = []
    else:
        labs = list(labels) if many else [labels]
        labs = [None if x is None else [int(v) for v in _np.asarray(x, dtype=_np.int64).ravel()] for x in labs]
    return _sand.render(aggs, _os.fspath(output), _count(size, "size", 16), 0 if height is None else _count(height, "height", 16),
                        [] if view is None else _vectors(view, "view"), _vectors(up, "up")[0], bool(circles),
                        bool(annotate), caps, _text(title, "title"), _text(colour_by, "colour_by"), labs, bool(scale_bar),
                        _positive(scale_bar_um, "dimensionless", "scale_bar_um", allow_zero=True), bool(transparent),
                        _count(columns, "columns", 0), bool(common_scale), _count(orientations, "orientations", 1),
                        _text(area, "area"), _count(seed, "seed", 0))


# --- collisions ------------------------------------------------------------------------------

def _source(x: AggregateLike, name: str, material: Material):
    if isinstance(x, (str, _os.PathLike)):
        x = _os.fspath(x)
        if x.split(":", 1)[0] not in generator_methods():  # a file, not a spec like 'tpca:n=200'
            _need_file(x, f"{name}: aggregate file")
        return x
    pos, r, info = _positions(x, name)
    if r is None:
        r = material.radius
    return (pos, float(r), info)


def collide(a: AggregateLike, b: AggregateLike, v: Union[float, str] = "1m/s", b_frac: float = 0.0, seed: int = 1,
            model: str = "", material: Union[str, PathLike, Material] = "quartz", threads: int = 1,
            dt: Optional[Union[float, str]] = None, dt_fraction: float = 0.1, tvis: Union[float, str] = 0.0,
            max_time: Optional[Union[float, str]] = None, max_wall: Union[float, str] = 0.0,
            frames: Optional[PathLike] = None, frame_every: int = 0, pictures: Optional[PathLike] = None,
            progress: Optional[Callable[[float, float], Optional[bool]]] = None,
            arrays: bool = True) -> Dict[str, Any]:
    """Collide two aggregates and return the settled outcome (`sand collide A B --v V --json`).

    a, b         projectile and target: a sand.Aggregate, ase.Atoms, an (N, 3) float64 array of
                 monomer centres [cm] (monomer radius: the material's), an extended-XYZ file or a
                 generator spec like 'tpca:n=200,df=2,kf=1.6' (seed 0 or absent: derived from seed)
    v            relative velocity (cgs cm/s, or with a unit: '1m/s'); default 1 m/s
    b_frac       impact parameter b / (R_out,1 + R_out,2), in [0, 1)
    seed         seed for orientations (and generated aggregates)
    model        contact-model preset, a name of sand.contact_models() (`sand models`) or pd09
                 (default '': the material file's `model`, else pd09, the default preset)
    material     'quartz' | 'ice' | a material .toml file | a sand.Material
    threads      OpenMP threads for the engine (results do not depend on it)
    dt           time step (s, or with a unit); default None: dt_fraction * t_c
    dt_fraction  automatic time step as a fraction of t_c
    tvis         viscoelastic normal damping time [s] (default 0: off)
    max_time     simulated-time limit (s or with a unit); default None: automatic
    max_wall     wall-clock limit [s]; 0 = none
    frames       write the trajectory here (extended XYZ, OVITO); frame_every steps between frames
                 (0 = automatic, about 200 frames)
    pictures     write PREFIX-before.png, PREFIX-after.png and PREFIX-panel.png
    progress     callable progress(t, t_max) [s], called between blocks of steps; return False
                 to stop the run (the record then says "not settled: stopped by the caller")
    arrays       add the per-monomer arrays to the record (projectile monomers first):
                 initial_positions (N, 3) [cm] at the start of the approach, positions (N, 3)
                 [cm] and velocities (N, 3) [cm/s] at the end, fragment (N,) int64 (an index
                 into record['fragments'], 0 = the largest) and origin (N,) (0 projectile,
                 1 target)

    Returns the record as a dict, with the keys of the CLI's collision.json (docs/collision.md):
    N1, N2, E [erg], E_over_N_Ebr, fragments (n, mass [g], phi_sigma, r_out [cm], ...),
    classification, settled, settle_reason, energy (the budget per channel [erg]), ...
    The engine runs with the GIL released; Ctrl-C stops it."""
    mat = _material(material)
    vel = _positive(v, "velocity", "v")
    bf = quantity(b_frac, "dimensionless", "b_frac")
    if not 0.0 <= bf < 1.0:
        raise Error(f"b_frac: must be in [0, 1), got {bf}")
    if _text(model, "model"):
        parse_contact_model(model)
    if progress is not None and not callable(progress):
        raise Error("progress: expected a callable progress(t, t_max) or None")
    dtf = quantity(dt_fraction, "dimensionless", "dt_fraction")  # its range: the engine's table
    return _sand.collide(
        _source(a, "a", mat), _source(b, "b", mat), vel, bf, _count(seed, "seed", 0), mat, model,
        _count(threads, "threads", 1), 0.0 if dt is None else _positive(dt, "time", "dt"), dtf,
        _positive(tvis, "time", "tvis", allow_zero=True),
        0.0 if max_time is None else _positive(max_time, "time", "max_time"),
        _positive(max_wall, "time", "max_wall", allow_zero=True), "" if frames is None else _os.fspath(frames),
        _count(frame_every, "frame_every", 0), "" if pictures is None else _os.fspath(pictures), progress,
        bool(arrays))


# --- studies ---------------------------------------------------------------------------------

def sweep(study: PathLike, out: Optional[PathLike] = None, jobs: Optional[int] = None, fake: Optional[float] = None,
          progress_interval: float = 10.0, errors: Optional[PathLike] = None, check: bool = True) -> Dict[str, Any]:
    """Run the collisions of a study (`sand sweep STUDY.toml -o OUT --jobs K`); resumable.

    study   the study TOML file (docs/study.md)
    out     the results file (JSON lines), appended to; tasks already in it are skipped
            (default: STUDY's stem + '.jsonl' in the current folder, as the command's)
    jobs    collisions in parallel, one thread each (default: every core, as the command's)
    fake    testing: replace each collision by a toy record after fake x (0.5..1.5) s of sleep
    progress_interval  seconds between progress lines (stderr)
    errors  failed tasks are appended here as JSON lines (default: OUT + '.errors.jsonl', as
            the command's)
    check   raise sand.SweepError when a collision failed (default, as the command exits 1);
            False returns the counts instead, failures in 'failed'

    Returns a dict: total, skipped, done, failed, seconds, jobs, results (the path), errors (the
    failed tasks' file), truncated_bytes (a torn last line cut from the results file)."""
    study = _need_file(study, "study file")
    if out is None:
        out = _os.path.splitext(_os.path.basename(study))[0] + ".jsonl"
    out = _os.fspath(out)
    f = -1.0 if fake is None else _positive(fake, "time", "fake", allow_zero=True)
    stats = _sand.sweep(study, out, 0 if jobs is None else _count(jobs, "jobs", 1), f,
                        _positive(progress_interval, "time", "progress_interval"),
                        out + ".errors.jsonl" if errors is None else _os.fspath(errors), _os.isatty(2))
    if check and stats["failed"]:
        raise SweepError(stats)
    return stats


_POINT_ARRAYS: Tuple[str, ...] = ("F_m_over_m0", "F", "b_values")


def analyse(results: Union[PathLike, Sequence[PathLike]], model: Optional[str] = None, bins_per_decade: int = 5,
            min_bins: int = 3, split: float = 0.25, b_weights: str = "midpoint", exclude_misses: bool = False,
            slope_fit: str = "bins", allow_mixed_versions: bool = False, hdf5: Optional[PathLike] = None,
            bootstrap: int = 200, interval: float = 0.68, bootstrap_seed: int = 2009, misses: str = "include",
            phi_with_misses: bool = False, q_min_M_r: float = 0.013, tables: Optional[PathLike] = None) -> Dict[str, Any]:
    """Impact-parameter averages, F(m), the seed's fits (`sand analyse RESULTS.jsonl --json`).

    results          a results file (JSON lines) or a list of them (merged without duplicates)
    model            analyse only the records of this contact model (needed when the results
                     hold several; analyse refuses mixed models otherwise)
    bins_per_decade  logarithmic mass bins per decade for F(m)
    q_min_M_r        q is fitted where M_r >= this (default 0.013: the seed's tables print q = 0
                     wherever M_r <= 0.0114), else q = 0; 0 gates by min_bins instead
    min_bins         with q_min_M_r = 0: occupied small-fragment bins needed to fit q
    split            power-law component: fragments up to this fraction of the total mass
    b_weights        'midpoint' (rings between samples) or 'trapezoid'
    misses           collisions that missed: 'include' (two unchanged aggregates, default),
                     'exclude' (dropped, weights renormalised) or 'exclude-local' (mass ratio < 0.1)
    exclude_misses   the same as misses='exclude'
    slope_fit        'bins' (least squares of ln F over the occupied log bins, default) or
                     'likelihood' (counts per monomer count)
    allow_mixed_versions  accept records written by different program versions
    hdf5             also write the analysis to this HDF5 file (`sand analyse --hdf5 FILE`:
                     points, per-b points, F(m), recipe tables; units and provenance as
                     attributes; docs/study.md)
    bootstrap        replicates per point for the intervals (orientations redrawn at each b;
                     0 = none; docs/study.md, "Uncertainties")
    interval         central share of the replicates each interval holds
    bootstrap_seed   seed of the bootstrap draws
    phi_with_misses  count missed collisions in phi_ratio (default: over the hits only)
    tables           write the recipe tables into this folder (what `sand analyse -o OUT` writes
                     into OUT/tables: global_*.csv, local_*.csv and ratio_*/ as the shipped
                     data/recipe names them, so sand.recipe.Recipe(tables=...) can read a
                     complete set); the files written are listed under 'tables'

    Returns the CLI's JSON as a dict (program, inputs, collisions, duplicates, points, per_b),
    with each point's F_m_over_m0 (bin centres [m0]), F (mass fraction per ln m) and b_values as
    numpy arrays, plus 'table' and 'table_per_b': dicts of numpy arrays, one entry per point for
    every scalar key (velocity [cm/s], mass_ratio, E_over_N_Ebr, q, M_r, M_G, sigma_G, ...;
    None -> NaN; each point's interval as <quantity>_lo and <quantity>_hi)."""
    if isinstance(results, (str, _os.PathLike)):
        results = [results]
    files = [_need_file(r, "results file") for r in results]
    if model:
        parse_contact_model(model)
    j = _sand.analyse(files, model or "", _count(bins_per_decade, "bins_per_decade", 1), _count(min_bins, "min_bins", 2),
                      quantity(split, "dimensionless", "split"), _text(b_weights, "b_weights"),
                      "exclude" if exclude_misses else _text(misses, "misses"), _text(slope_fit, "slope_fit"),
                      bool(allow_mixed_versions), "" if hdf5 is None else _os.fspath(hdf5),
                      _count(bootstrap, "bootstrap", 0), quantity(interval, "dimensionless", "interval"),
                      _count(bootstrap_seed, "bootstrap_seed", 0), bool(phi_with_misses),
                      quantity(q_min_M_r, "dimensionless", "q_min_M_r"), "" if tables is None else _os.fspath(tables))
    for key, table in (("points", "table"), ("per_b", "table_per_b")):
        for p in j[key]:
            for k in _POINT_ARRAYS:
                p[k] = _np.asarray(p[k], dtype=_np.float64)
        j[table] = _columns(j[key])
    return j


def growth(results: Union[PathLike, Sequence[PathLike]], model: Optional[str] = None, bootstrap: int = 1000,
           interval: float = 0.68, bootstrap_seed: int = 2009, b_weights: str = "midpoint",
           allow_mixed_versions: bool = False) -> Dict[str, Any]:
    """Growth efficiency f_gro = (M_largest - M_target) / M_projectile against velocity, averaged
    over b with the seed's area weights, and the growth threshold where it falls through 0, per
    class and contact model (`sand growth RESULTS.jsonl --json`; docs/ice.md).

    results          a results file (JSON lines) or a list of them (merged without duplicates)
    model            only this contact model's records (default: every model, a curve set each)
    bootstrap        whole-curve replicates for the intervals (realisations and orientations
                     redrawn; 0 = none)
    interval         central share of the replicates each interval holds
    bootstrap_seed   seed of the bootstrap draws
    b_weights        'midpoint' (rings between samples) or 'trapezoid'
    allow_mixed_versions  accept records written by different program versions

    Returns the CLI's JSON as a dict: 'curves', each with class, model, material, mass_ratio,
    'points' (velocity [cm/s], f_gro, f_gro_lo, f_gro_hi, E_over_N_Ebr, collisions, misses,
    f_gro_per_b) and 'threshold' (velocity [cm/s] or None when outside the grid, where, lo, hi)."""
    if isinstance(results, (str, _os.PathLike)):
        results = [results]
    files = [_need_file(r, "results file") for r in results]
    if model:
        parse_contact_model(model)
    return _sand.growth(files, model or "", _text(b_weights, "b_weights"), _count(bootstrap, "bootstrap", 0),
                        quantity(interval, "dimensionless", "interval"), _count(bootstrap_seed, "bootstrap_seed", 0),
                        bool(allow_mixed_versions))


def _columns(points: List[Dict[str, Any]]) -> Dict[str, _np.ndarray]:
    cols = {}
    if not points:
        return cols
    for k, v in points[0].items():
        if k in _POINT_ARRAYS:
            continue
        if k == "interval":  # {quantity: [lo, hi]} -> columns <quantity>_lo, <quantity>_hi
            for q in v:
                for end, i in (("lo", 0), ("hi", 1)):
                    cols[q + "_" + end] = _np.array([p["interval"].get(q, [_math.nan] * 2)[i] for p in points],
                                                    dtype=_np.float64)
            continue
        vals = [p[k] for p in points]
        if k == "b_frac":
            cols[k] = _np.array([_math.nan if x == "averaged" else x for x in vals], dtype=_np.float64)
        elif all(isinstance(x, str) for x in vals):
            cols[k] = _np.array(vals)
        elif all(isinstance(x, bool) for x in vals):
            cols[k] = _np.array(vals, dtype=bool)
        else:
            cols[k] = _np.array([_math.nan if x is None else x for x in vals], dtype=_np.float64)
    return cols
