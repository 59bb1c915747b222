"""The control callback compiled to native code with numba, called by MuJoCo without the GIL.

MuJoCo accepts a C function pointer as ``mjcb_control``. The function below has the C
signature ``void cb(const mjModel*, mjData*)``; it reads the addresses of the arrays it
needs from a process-wide context block (``vmgrasp_cb_ctx``, a symbol bound at import to
a numpy buffer) that :func:`bind` fills for one model/data pair. Because the block is
reached through a linker symbol and not through a baked-in address, numba can cache the
compiled function on disk across processes.

The arithmetic is the same as vmgrasp.numpy_callback (tests compare them).
"""

from __future__ import annotations

import math

import llvmlite.binding as llvm_binding
import llvmlite.ir as llvm_ir
import mujoco
import numba
import numpy as np
from numba import carray, types

from vmgrasp.planning.element_table import ElementTable

_SYMBOL = "vmgrasp_cb_ctx"
_N_SLOTS = 40
_CTX = np.zeros(_N_SLOTS, dtype=np.int64)
llvm_binding.add_symbol(_SYMBOL, _CTX.ctypes.data)

# Slots of the context block.
(
    NA, NR, NSITE, NBODY, NTEN, NU,
    P_TEN_LENGTH, P_TEN_VELOCITY, P_CTRL, P_SITE_XPOS, P_XIPOS, P_XFRC, P_CVEL, P_SUBTREE_COM,
    P_ATT_TENDON, P_ATT_ACT, P_ATT_C1, P_ATT_TAU,
    P_REP_SITE, P_REP_BODY, P_REP_ROOT, P_REP_KIND, P_REP_ORIGIN, P_REP_DIR,
    P_REP_REST, P_REP_K, P_REP_CMAX, P_REP_GAMMA,
) = range(28)  # fmt: skip


@numba.extending.intrinsic
def _ctx_address(typingctx):
    sig = types.int64()

    def codegen(context, builder, signature, args):
        module = builder.module
        gv = module.globals.get(_SYMBOL)
        if gv is None:
            gv = llvm_ir.GlobalVariable(module, llvm_ir.IntType(64), _SYMBOL)
            gv.linkage = "external"
        return builder.ptrtoint(gv, llvm_ir.IntType(64))

    return sig, codegen


@numba.extending.intrinsic
def _f64_ptr(typingctx, address):
    sig = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(signature.return_type))

    return sig, codegen


@numba.extending.intrinsic
def _i64_ptr(typingctx, address):
    sig = types.CPointer(types.int64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(signature.return_type))

    return sig, codegen


@numba.njit(cache=True, fastmath=False)
def virtual_forces(
    ten_length, ten_velocity, ctrl, site_xpos, xipos, xfrc, cvel, subtree_com,
    att_tendon, att_act, att_c1, att_tau,
    rep_site, rep_body, rep_root, rep_kind, rep_origin, rep_dir, rep_rest, rep_k, rep_cmax, rep_gamma,
):  # fmt: skip
    """Evaluate all elements: contractive damping into ctrl, repulsions into xfrc."""
    for i in range(att_tendon.shape[0]):
        t = att_tendon[i]
        ctrl[att_act[i]] = -att_c1[i] * math.exp(-ten_length[t] / att_tau[i]) * ten_velocity[t]
    for j in range(rep_body.shape[0]):
        b = rep_body[j]
        for c in range(6):
            xfrc[b, c] = 0.0
    for j in range(rep_site.shape[0]):
        s = rep_site[j]
        b = rep_body[j]
        r = rep_root[j]
        px = site_xpos[s, 0]
        py = site_xpos[s, 1]
        pz = site_xpos[s, 2]
        rx = px - rep_origin[j, 0]
        ry = py - rep_origin[j, 1]
        rz = pz - rep_origin[j, 2]
        ax = rep_dir[j, 0]
        ay = rep_dir[j, 1]
        az = rep_dir[j, 2]
        along = rx * ax + ry * ay + rz * az
        if rep_kind[j] == 1:  # line: remove the axial part
            rx -= along * ax
            ry -= along * ay
            rz -= along * az
        elif rep_kind[j] == 2:  # plane: keep only the normal part
            rx = along * ax
            ry = along * ay
            rz = along * az
        dist = math.sqrt(rx * rx + ry * ry + rz * rz)
        rest = rep_rest[j]
        reach = rep_gamma[j] * rest
        if dist >= reach:
            continue
        inv = 1.0 / max(dist, 1e-12)
        nx = rx * inv
        ny = ry * inv
        nz = rz * inv
        # point velocity from the body's com-based spatial velocity
        wx = cvel[b, 0]
        wy = cvel[b, 1]
        wz = cvel[b, 2]
        qx = px - subtree_com[r, 0]
        qy = py - subtree_com[r, 1]
        qz = pz - subtree_com[r, 2]
        vx = cvel[b, 3] + wy * qz - wz * qy
        vy = cvel[b, 4] + wz * qx - wx * qz
        vz = cvel[b, 5] + wx * qy - wy * qx
        rate = vx * nx + vy * ny + vz * nz
        f = -rep_k[j] * min(dist - rest, 0.0) - rep_cmax[j] / reach * (reach - dist) * rate
        fx = f * nx
        fy = f * ny
        fz = f * nz
        lx = px - xipos[b, 0]
        ly = py - xipos[b, 1]
        lz = pz - xipos[b, 2]
        xfrc[b, 0] += fx
        xfrc[b, 1] += fy
        xfrc[b, 2] += fz
        xfrc[b, 3] += ly * fz - lz * fy
        xfrc[b, 4] += lz * fx - lx * fz
        xfrc[b, 5] += lx * fy - ly * fx


@numba.cfunc(types.void(types.int64, types.int64), cache=True)
def _control_callback(model_ptr, data_ptr):  # pragma: no cover - runs inside MuJoCo
    ctx = carray(_i64_ptr(_ctx_address()), (_N_SLOTS,))
    na = ctx[NA]
    nr = ctx[NR]
    nsite = ctx[NSITE]
    nbody = ctx[NBODY]
    nten = ctx[NTEN]
    nu = ctx[NU]
    virtual_forces(
        carray(_f64_ptr(ctx[P_TEN_LENGTH]), (nten,)),
        carray(_f64_ptr(ctx[P_TEN_VELOCITY]), (nten,)),
        carray(_f64_ptr(ctx[P_CTRL]), (nu,)),
        carray(_f64_ptr(ctx[P_SITE_XPOS]), (nsite, 3)),
        carray(_f64_ptr(ctx[P_XIPOS]), (nbody, 3)),
        carray(_f64_ptr(ctx[P_XFRC]), (nbody, 6)),
        carray(_f64_ptr(ctx[P_CVEL]), (nbody, 6)),
        carray(_f64_ptr(ctx[P_SUBTREE_COM]), (nbody, 3)),
        carray(_i64_ptr(ctx[P_ATT_TENDON]), (na,)),
        carray(_i64_ptr(ctx[P_ATT_ACT]), (na,)),
        carray(_f64_ptr(ctx[P_ATT_C1]), (na,)),
        carray(_f64_ptr(ctx[P_ATT_TAU]), (na,)),
        carray(_i64_ptr(ctx[P_REP_SITE]), (nr,)),
        carray(_i64_ptr(ctx[P_REP_BODY]), (nr,)),
        carray(_i64_ptr(ctx[P_REP_ROOT]), (nr,)),
        carray(_i64_ptr(ctx[P_REP_KIND]), (nr,)),
        carray(_f64_ptr(ctx[P_REP_ORIGIN]), (nr, 3)),
        carray(_f64_ptr(ctx[P_REP_DIR]), (nr, 3)),
        carray(_f64_ptr(ctx[P_REP_REST]), (nr,)),
        carray(_f64_ptr(ctx[P_REP_K]), (nr,)),
        carray(_f64_ptr(ctx[P_REP_CMAX]), (nr,)),
        carray(_f64_ptr(ctx[P_REP_GAMMA]), (nr,)),
    )


def _address(array: np.ndarray, dtype: type) -> int:
    if array.dtype != dtype or not array.flags["C_CONTIGUOUS"]:
        raise TypeError(f"callback array must be C-contiguous {np.dtype(dtype)}")
    return int(array.ctypes.data)


class Binding:
    """Holds the arrays whose addresses are in the context block while it is bound."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, table: ElementTable) -> None:
        self.keep = (model, data, table)

    def fill(self) -> None:
        """Write every address and size into the context block."""
        model, data, t = self.keep
        _CTX[:] = 0
        _CTX[NA] = t.n_attractions
        _CTX[NR] = t.n_repulsions
        _CTX[NSITE] = model.nsite
        _CTX[NBODY] = model.nbody
        _CTX[NTEN] = model.ntendon
        _CTX[NU] = model.nu
        f64, i64 = np.float64, np.int64
        for slot, arr in (
            (P_TEN_LENGTH, data.ten_length), (P_TEN_VELOCITY, data.ten_velocity), (P_CTRL, data.ctrl),
            (P_SITE_XPOS, data.site_xpos), (P_XIPOS, data.xipos), (P_XFRC, data.xfrc_applied),
            (P_CVEL, data.cvel), (P_SUBTREE_COM, data.subtree_com),
            (P_ATT_C1, t.att_c1), (P_ATT_TAU, t.att_tau), (P_REP_ORIGIN, t.rep_origin),
            (P_REP_DIR, t.rep_dir), (P_REP_REST, t.rep_rest), (P_REP_K, t.rep_k),
            (P_REP_CMAX, t.rep_cmax), (P_REP_GAMMA, t.rep_gamma),
        ):  # fmt: skip
            _CTX[slot] = _address(arr, f64)
        for slot, arr in (
            (P_ATT_TENDON, t.att_tendon), (P_ATT_ACT, t.att_actuator), (P_REP_SITE, t.rep_site),
            (P_REP_BODY, t.rep_body), (P_REP_ROOT, t.rep_root), (P_REP_KIND, t.rep_kind),
        ):  # fmt: skip
            _CTX[slot] = _address(arr, i64)

    @staticmethod
    def clear() -> None:
        """Zero the context block (the callback then evaluates no element)."""
        _CTX[:] = 0


def function_pointer():
    """The ctypes function pointer of the compiled callback, for ``set_mjcb_control``."""
    return _control_callback.ctypes


def apply_virtual_forces(model: mujoco.MjModel, data: mujoco.MjData, table: ElementTable) -> None:
    """Call the compiled kernel directly from Python (used by the tests)."""
    t = table
    virtual_forces(
        data.ten_length, data.ten_velocity, data.ctrl, data.site_xpos, data.xipos, data.xfrc_applied,
        data.cvel, data.subtree_com, t.att_tendon, t.att_actuator, t.att_c1, t.att_tau,
        t.rep_site, t.rep_body, t.rep_root, t.rep_kind, t.rep_origin, t.rep_dir, t.rep_rest,
        t.rep_k, t.rep_cmax, t.rep_gamma,
    )  # fmt: skip
