"""sand.Aggregate and the conversion to and from ase.Atoms (ase is imported only when used)."""
import math

import numpy as np


class Aggregate:
    """Equal spherical monomers given by their centres.

    positions  (N, 3) float64 array of monomer centres [cm]
    radius     monomer radius a [cm]
    info       free-form provenance (generator, parameters, seed, program version): a dict
    """

    def __init__(self, positions, radius=6e-5, info=None):
        a = np.array(positions, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"positions: expected an (N, 3) array of monomer centres [cm], got shape {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError("positions: contains NaN or infinite values")
        r = float(radius)
        if not (math.isfinite(r) and r > 0):
            raise ValueError(f"radius: monomer radius must be positive and finite, got {radius} cm")
        self.positions = a
        self.radius = r
        self.info = dict(info or {})

    def __len__(self):
        return self.positions.shape[0]

    @property
    def n(self):
        """number of monomers"""
        return self.positions.shape[0]

    def centre_of_mass(self):
        """the mean of the monomer centres [cm]"""
        return self.positions.mean(axis=0)

    def __repr__(self):
        return f"sand.Aggregate(N={self.n}, radius={self.radius:g} cm)"


def to_ase(aggregate, symbol="Si", radius=None):
    """An ase.Atoms of the monomers: positions in Angstrom (ase's unit; 1 cm = 1e8 A), one atom
    of `symbol` per monomer, the monomer radius [cm] in atoms.info['sand_radius_cm'] and the
    aggregate's info in atoms.info['sand_info']. Accepts a sand.Aggregate or an (N, 3) array
    in cm with `radius` [cm]."""
    import ase  # lazily: ase is optional (Debian python3-ase)

    if isinstance(aggregate, Aggregate):
        pos, r, info = aggregate.positions, aggregate.radius, aggregate.info
    else:
        pos, r, info = np.asarray(aggregate, dtype=np.float64), radius, {}
        if pos.ndim != 2 or pos.shape[1] != 3:
            raise ValueError(f"aggregate: expected an (N, 3) array of monomer centres [cm], got shape {pos.shape}")
    if radius is not None:
        r = float(radius)
    if r is None:
        raise ValueError("radius: give the monomer radius [cm] with a bare positions array")
    atoms = ase.Atoms(symbols=[symbol] * len(pos), positions=pos * 1e8)
    atoms.info["sand_radius_cm"] = float(r)
    atoms.info["sand_info"] = dict(info)
    return atoms


def from_ase(atoms, radius=None):
    """A sand.Aggregate from an ase.Atoms: positions converted from Angstrom to cm; radius [cm]
    from the argument, else atoms.info['sand_radius_cm'] (as to_ase writes it), else 0.6 um."""
    if radius is None:
        radius = atoms.info.get("sand_radius_cm", 6e-5)
    info = dict(atoms.info.get("sand_info", {}))
    return Aggregate(np.asarray(atoms.get_positions(), dtype=np.float64) * 1e-8, radius, info)
