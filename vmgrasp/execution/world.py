"""The physical world that judges a plan: real hand, real object, its support.

It knows only the plan file's contents (palm pose, joint trajectory) and the real
object; it never imports the planner's mechanisms or force laws.

* The hand: the same kinematics as the planning hand, with collisions, friction, joint
  damping, armature and friction loss, and position servos (vmgrasp.physical_hand).
  Its root (the forearm) is a free body welded to a mocap body, the "arm", which
  carries it; every hand body has gravcomp = 1, as the arm's controller carries the
  hand's weight.
* The object: a free body of the given shape, density and friction.
* The support, as in the paper: a table under an upright cylinder, a stand with four
  beads under a sphere, an elevated platform under a flat box whose grasped part
  overhangs the platform's edge by OVERHANG; or, when the object names one, a table
  whose edge its grasped part overhangs (TableEdge). A floor lies FLOOR_DROP below the support,
  so that a dropped object comes to rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.errors import TemplateError
from vmgrasp.execution.objects import MeshShape, RealObject, TableEdge
from vmgrasp.execution.physical_hand import add_servos
from vmgrasp.hand import FINGERS, ROOT_BODY, place_hand
from vmgrasp.poses import Pose
from vmgrasp.resources import world_skeleton_path

OVERHANG = 0.045
"""How far [m] the flat box's near edge overhangs its platform."""
FLOOR_DROP = 0.3
"""Depth [m] of the floor below the support."""
BEAD_RADIUS = 0.006
"""Radius [m] of the four beads a sphere rests on."""

OBJECT_PRIORITY = 1
"""Contact priority of the object's geoms: above the hand's and the support's (0), so that
every contact of the object takes the object's friction (RealObject.friction). Without it
MuJoCo takes the larger of the two geoms' coefficients, and the hand's skin (1.0) and pads
(1.2) would hide any object friction below theirs."""

SENSORS = ("obj_rel_pos", "obj_rel_quat", "obj_pos", "obj_linvel")
"""Sensors, in order: object position (3) and orientation (4) in the palm frame, object
position (3) and linear velocity (3) in the world."""


@dataclass
class World:
    """A compiled physical world.

    Attributes:
        model: the MuJoCo model.
        obj: the real object.
        palm: the palm pose at the start (the plan's).
        arm_pose: the mocap arm's (= forearm's) pose at the start.
        actuator_joints: commanded joint name of each actuator, in actuator order.
        object_body: body id of the object.
        object_geoms: geom ids of the object.
        support_geoms: geom ids of the support (not the floor).
        hand_geoms: geom ids of the hand.
        finger_of_body: finger prefix ('ff' ... 'th', 'palm') of each hand body id.
    """

    model: mujoco.MjModel
    obj: RealObject
    palm: Pose
    arm_pose: Pose
    actuator_joints: tuple[str, ...]
    object_body: int
    object_geoms: tuple[int, ...]
    support_geoms: tuple[int, ...]
    hand_geoms: tuple[int, ...]
    finger_of_body: dict[int, str]

    def sensor_slices(self) -> dict[str, slice]:
        """Where each sensor lies in sensordata."""
        out = {}
        for name in SENSORS:
            s = self.model.sensor(name)
            out[name] = slice(int(s.adr[0]), int(s.adr[0] + s.dim[0]))
        return out


def _yaw_quat(rot: np.ndarray, axis: int) -> np.ndarray:
    """Rotation about world z that turns world x towards the horizontal part of ``rot``'s column."""
    heading = rot[:2, axis]
    angle = float(np.arctan2(heading[1], heading[0])) if np.linalg.norm(heading) > 1e-9 else 0.0
    return np.array([np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)])


def _bead_stand(spec: mujoco.MjSpec, shape, z_top: float) -> None:
    """Four beads under a sphere on a post (the paper's stand)."""
    support = spec.find_default("support")
    centre = np.asarray(shape.pose.position)
    r = shape.radius
    ring = 0.5 * r
    for k in range(4):
        a = np.pi / 4 + k * np.pi / 2
        contact_dir = np.array([ring * np.cos(a), ring * np.sin(a), -np.sqrt(r * r - ring * ring)]) / r
        bead = centre + (r + BEAD_RADIUS) * contact_dir
        spec.worldbody.add_geom(
            name=f"support_bead{k}", default=support, type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[BEAD_RADIUS, 0, 0], pos=bead,
        )  # fmt: skip
    top = float(bead[2])
    post = [ring + BEAD_RADIUS, (top - (z_top - 0.15)) / 2, 0]
    spec.worldbody.add_geom(
        name="support_post", default=support, type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=post,
        pos=[centre[0], centre[1], top - post[1]],
    )  # fmt: skip


def _platform(spec: mujoco.MjSpec, shape, z_top: float) -> None:
    """A platform under a flat box, its grasped near edge overhanging by OVERHANG."""
    centre = np.asarray(shape.pose.position)
    rot = shape.pose.rotation
    # the platform carries the box from OVERHANG behind its near edge (local -y) onwards
    start, end = -shape.length / 2 + OVERHANG, shape.length / 2 + 0.15
    mid = centre + rot[:, 1] * (start + end) / 2
    half = [(end - start) / 2, shape.width / 2 + 0.1, 0.02]
    spec.worldbody.add_geom(
        name="support_platform", default=spec.find_default("support"), type=mujoco.mjtGeom.mjGEOM_BOX, size=half,
        pos=[mid[0], mid[1], z_top - 0.02], quat=_yaw_quat(rot, 1),
    )  # fmt: skip


def _table(spec: mujoco.MjSpec, shape, z_top: float) -> None:
    """A table under the object."""
    centre = np.asarray(shape.pose.position)
    spec.worldbody.add_geom(
        name="support_table", default=spec.find_default("support"), type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[TABLE_HALF, TABLE_HALF, 0.02], pos=[centre[0], centre[1], z_top - 0.02],
    )  # fmt: skip


TABLE_HALF = 0.3
"""Half side [m] of the table (and of the edge table's top)."""


def _edge_table(spec: mujoco.MjSpec, edge: TableEdge, z_top: float) -> None:
    """A table whose edge passes through ``edge.point``, the table behind it (against ``edge.outward``)."""
    out = np.asarray(edge.outward)
    centre = np.asarray(edge.point) - TABLE_HALF * out
    angle = float(np.arctan2(out[1], out[0]))
    spec.worldbody.add_geom(
        name="support_table", default=spec.find_default("support"), type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[TABLE_HALF, TABLE_HALF, 0.02], pos=[centre[0], centre[1], z_top - 0.02],
        quat=[np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)],
    )  # fmt: skip


SUPPORTS = {"sphere": _bead_stand, "box": _platform}
"""The support that holds an object of each shape kind before the grasp (a table for the
others: cylinders, meshes). Keyed by shape kind, not grasp type: the judge knows objects,
not planners."""

GEOM_TYPES = {
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    "box": mujoco.mjtGeom.mjGEOM_BOX,
}
"""MuJoCo geom type of each primitive named by Template.geom()."""


def _add_support(spec: mujoco.MjSpec, obj: RealObject, z_top: float) -> None:
    if obj.support is not None:
        _edge_table(spec, obj.support, z_top)
        return
    SUPPORTS.get(obj.kind, _table)(spec, obj.shape, z_top)


def add_object_body(spec: mujoco.MjSpec, obj: RealObject, name: str = "object") -> mujoco.MjsBody:
    """Add ``obj`` to ``spec`` as a free body called ``name``, with one geom per mesh piece
    (or its primitive): the object's density and friction, and contact priority
    OBJECT_PRIORITY. Its geoms are named ``{name}_geom``, ``{name}_geom1``, ..."""
    pose = obj.pose
    body = spec.worldbody.add_body(name=name, pos=np.asarray(pose.position), quat=np.asarray(pose.quaternion))
    body.add_freejoint(name=f"{name}_free")

    default = spec.find_default("object")

    def object_geom(geom_name: str) -> mujoco.MjsGeom:
        geom = body.add_geom(name=geom_name, default=default) if default is not None else body.add_geom(name=geom_name)
        geom.density = obj.density
        geom.friction = [obj.friction, 0.005, 0.0001]
        geom.priority = OBJECT_PRIORITY
        return geom

    geom = object_geom(f"{name}_geom")
    shape = obj.shape
    if isinstance(shape, MeshShape):
        for k, (vertices, faces) in enumerate(shape.vertices_faces()):
            if k:  # one geom per piece, alike but for the mesh
                geom = object_geom(f"{name}_geom{k}")
            spec.add_mesh(name=f"{name}_mesh{k}", uservert=vertices.reshape(-1), userface=faces.reshape(-1))
            geom.type = mujoco.mjtGeom.mjGEOM_MESH
            geom.meshname = f"{name}_mesh{k}"
    else:
        kind, size = shape.geom()
        geom.type = GEOM_TYPES[kind]
        geom.size = size
    return body


def _add_object(spec: mujoco.MjSpec, obj: RealObject) -> None:
    add_object_body(spec, obj)
    for name, sensor_type, extra in (
        ("obj_rel_pos", mujoco.mjtSensor.mjSENS_FRAMEPOS, "rh_palm"),
        ("obj_rel_quat", mujoco.mjtSensor.mjSENS_FRAMEQUAT, "rh_palm"),
        ("obj_pos", mujoco.mjtSensor.mjSENS_FRAMEPOS, ""),
        ("obj_linvel", mujoco.mjtSensor.mjSENS_FRAMELINVEL, ""),
    ):
        sensor = spec.add_sensor(name=name, type=sensor_type, objtype=mujoco.mjtObj.mjOBJ_BODY, objname="object")
        if extra:
            sensor.reftype = mujoco.mjtObj.mjOBJ_BODY
            sensor.refname = extra


def build_world(palm: Pose, obj: RealObject, wrist: dict[str, float] | None = None) -> World:
    """Compile the physical world for a plan's palm pose, its wrist angles [rad] (zero when
    not given) and a real object."""
    spec = mujoco.MjSpec.from_file(str(world_skeleton_path()))
    spec.compiler.degree = False
    arm_pose = place_hand(spec, palm, wrist)
    root = spec.body(ROOT_BODY)
    root.add_freejoint(name="rh_root")
    for body in spec.bodies:
        if body.name.startswith("rh_"):
            body.gravcomp = 1.0
    arm = spec.worldbody.add_body(name="arm", mocap=True, pos=np.asarray(arm_pose.position))
    arm.quat = np.asarray(arm_pose.quaternion)
    weld = spec.add_equality(name="arm_weld", type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY)
    weld.name1 = "arm"
    weld.name2 = ROOT_BODY
    weld.solref = [0.005, 1.0]
    add_servos(spec)
    _add_object(spec, obj)
    z_top = obj.shape.lowest_z()
    _add_support(spec, obj, z_top)
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], pos=[0, 0, z_top - FLOOR_DROP],
        default=spec.find_default("support"),
    )  # fmt: skip
    try:
        model = spec.compile()
    except ValueError as exc:  # MuJoCo refuses the model (a degenerate mesh, say)
        raise TemplateError(f"the object cannot be simulated: {str(exc).splitlines()[0]}") from None
    hand_root = model.body(ROOT_BODY).id
    hand_geoms = tuple(g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] == hand_root)
    finger_of_body = {}
    for b in range(model.nbody):
        if model.body_rootid[b] == hand_root:
            name = model.body(b).name.removeprefix("rh_")
            finger_of_body[b] = next((f for f in FINGERS if name.startswith(f)), "palm")
    support = tuple(g for g in range(model.ngeom) if model.geom(g).name.startswith("support_"))
    obj_body = model.body("object").id
    return World(
        model=model,
        obj=obj,
        palm=palm,
        arm_pose=arm_pose,
        actuator_joints=tuple(model.actuator(i).name.removeprefix("servo_") for i in range(model.nu)),
        object_body=obj_body,
        object_geoms=tuple(g for g in range(model.ngeom) if model.geom_bodyid[g] == obj_body),
        support_geoms=support,
        hand_geoms=hand_geoms,
        finger_of_body=finger_of_body,
    )
