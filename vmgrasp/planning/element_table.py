"""The virtual elements of a compiled coupled model, as flat arrays for the callback."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.params import Params
from vmgrasp.planning.force_laws import tau_from_d
from vmgrasp.planning.mechanisms.base import MechanismParts


@dataclass(frozen=True)
class ElementTable:
    """Indices and coefficients of every element the control callback evaluates.

    Attractions (contractive springs): the linear spring k_ij and damping c0 are native
    tendon properties; the callback adds -c1 exp(-L/tau) dL/dt through the tendon's
    actuator. Repulsions: the callback computes the ReLU spring and damper along the
    offset from the template core and applies it at the site through ``xfrc_applied``.
    """

    att_tendon: np.ndarray  # int64 (na,)
    att_actuator: np.ndarray  # int64 (na,)
    att_c1: np.ndarray  # float64 (na,) [N*s/m]
    att_tau: np.ndarray  # float64 (na,) [m]
    rep_site: np.ndarray  # int64 (nr,)
    rep_body: np.ndarray  # int64 (nr,)
    rep_root: np.ndarray  # int64 (nr,) root body of the site's tree (for cvel)
    rep_kind: np.ndarray  # int64 (nr,) CORE_POINT/LINE/PLANE
    rep_origin: np.ndarray  # float64 (nr, 3) [m]
    rep_dir: np.ndarray  # float64 (nr, 3)
    rep_rest: np.ndarray  # float64 (nr,) [m]
    rep_k: np.ndarray  # float64 (nr,) [N/m]
    rep_cmax: np.ndarray  # float64 (nr,) [N*s/m]
    rep_gamma: np.ndarray  # float64 (nr,)

    @property
    def n_attractions(self) -> int:
        """Number of contractive springs."""
        return len(self.att_tendon)

    @property
    def n_repulsions(self) -> int:
        """Number of repelled points."""
        return len(self.rep_site)

    @staticmethod
    def build(model: mujoco.MjModel, parts: MechanismParts, params: Params) -> ElementTable:
        """Resolve the mechanism's named elements against the compiled model."""
        na = len(parts.attractions)
        rep_sites = [model.site(r.site).id for r in parts.repulsions]
        rep_bodies = [int(model.site_bodyid[s]) for s in rep_sites]
        nr = len(rep_sites)
        core = parts.core
        return ElementTable(
            att_tendon=np.array([model.tendon(a.name).id for a in parts.attractions], dtype=np.int64),
            att_actuator=np.array([model.actuator(a.name).id for a in parts.attractions], dtype=np.int64),
            att_c1=np.full(na, params.c1),
            att_tau=np.full(na, tau_from_d(params.d)),
            rep_site=np.array(rep_sites, dtype=np.int64),
            rep_body=np.array(rep_bodies, dtype=np.int64),
            rep_root=np.array([int(model.body_rootid[b]) for b in rep_bodies], dtype=np.int64),
            rep_kind=np.full(nr, core.kind, dtype=np.int64),
            rep_origin=np.tile(np.asarray(core.origin, dtype=float), (nr, 1)),
            rep_dir=np.tile(np.asarray(core.direction, dtype=float), (nr, 1)),
            rep_rest=np.array([r.rest for r in parts.repulsions], dtype=float),
            rep_k=np.full(nr, params.k_obj),
            rep_cmax=np.full(nr, params.c_max),
            rep_gamma=np.full(nr, params.gamma),
        )
