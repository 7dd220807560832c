"""sand.Aggregate and the conversion to and from ase.Atoms (ase is imported only when used)."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Dict, Optional

import numpy as np

from . import _sand
from ._sand import Error

if TYPE_CHECKING:  # ase is optional (Debian python3-ase)
    import ase


def as_positions(x: Any, name: str) -> np.ndarray:
    """x as a C-contiguous (N, 3) float64 array of monomer centres [cm], N >= 1, every value finite;
    sand.Error naming `name` otherwise. The one check of the package (the compiled module's)."""
    return _sand.positions(x, name)


def check_radius(r: Any, name: str = "radius") -> float:
    """A monomer radius [cm] as a float: positive and finite, else sand.Error naming `name`."""
    try:
        x = float(r)
    except (TypeError, ValueError):
        raise Error(f"{name}: monomer radius must be a number [cm], got {r!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise Error(f"{name}: monomer radius must be positive and finite, got {r} cm")
    return x


class Aggregate:
    """Equal spherical monomers given by their centres.

    positions  (N, 3) float64 array of monomer centres [cm] (a copy of what is given)
    radius     monomer radius a [cm]
    info       free-form provenance (generator, parameters, seed, program version): a dict
    """

    positions: np.ndarray
    radius: float
    info: Dict[str, Any]

    def __init__(self, positions: Any, radius: float = 6e-5, info: Optional[Dict[str, Any]] = None) -> None:
        a = as_positions(positions, "positions")
        self.positions = a.copy() if a is positions else a
        self.radius = check_radius(radius)
        self.info = dict(info or {})

    def __len__(self) -> int:
        return self.positions.shape[0]

    @property
    def n(self) -> int:
        """number of monomers"""
        return self.positions.shape[0]

    def centre_of_mass(self) -> np.ndarray:
        """the mean of the monomer centres [cm]"""
        return self.positions.mean(axis=0)

    def __repr__(self) -> str:
        return f"sand.Aggregate(n={self.n}, radius={self.radius:g} cm)"


def to_ase(aggregate: Any, symbol: str = "Si", radius: Optional[float] = None) -> "ase.Atoms":
    """An ase.Atoms of the monomers: positions in Angstrom (ase's unit; 1 cm = 1e8 A), one atom
    of `symbol` per monomer, the monomer radius [cm] in atoms.info['sand_radius_cm'] and the
    aggregate's info in atoms.info['sand_info']. Accepts a sand.Aggregate or an (N, 3) array
    in cm with `radius` [cm]."""
    import ase  # lazily: ase is optional (Debian python3-ase)

    if isinstance(aggregate, Aggregate):
        pos, r, info = aggregate.positions, aggregate.radius, aggregate.info
    else:
        pos, r, info = as_positions(aggregate, "aggregate"), radius, {}
    if radius is not None:
        r = check_radius(radius)
    if r is None:
        raise Error("radius: give the monomer radius [cm] with a bare positions array")
    atoms = ase.Atoms(symbols=[symbol] * len(pos), positions=pos * 1e8)
    atoms.info["sand_radius_cm"] = float(r)
    atoms.info["sand_info"] = dict(info)
    return atoms


def from_ase(atoms: "ase.Atoms", radius: Optional[float] = None) -> Aggregate:
    """A sand.Aggregate from an ase.Atoms: positions converted from Angstrom to cm; radius [cm]
    from the argument, else atoms.info['sand_radius_cm'] (as to_ase writes it), else 0.6 um."""
    if radius is None:
        radius = atoms.info.get("sand_radius_cm", 6e-5)
    info = dict(atoms.info.get("sand_info", {}))
    return Aggregate(np.asarray(atoms.get_positions(), dtype=np.float64) * 1e-8, radius, info)
