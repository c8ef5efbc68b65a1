"""Robot models: a URDF (or an example-robot-data robot) loaded into Pinocchio.

Pinocchio is the single source of kinematics and dynamics: D(q) from CRBA,
C(q, q_dot) q_dot + G(q) from ``nonLinearEffects``, G(q) from
``computeGeneralizedGravity`` and forward dynamics from ABA. The actuated
joints can be chosen; the others are locked through Pinocchio's reduced model.
yourdfpy is used only to give useful messages for a broken URDF and to find
mimic joints and visual meshes before Pinocchio sees the file.
"""

from __future__ import annotations

import importlib.metadata
import os
import tempfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import RobotError

#: Pinocchio joint short names -> our joint types.
_JOINT_TYPES = {
    "JointModelRX": "revolute",
    "JointModelRY": "revolute",
    "JointModelRZ": "revolute",
    "JointModelRevoluteUnaligned": "revolute",
    "JointModelRUBX": "continuous",
    "JointModelRUBY": "continuous",
    "JointModelRUBZ": "continuous",
    "JointModelRevoluteUnboundedUnaligned": "continuous",
    "JointModelPX": "prismatic",
    "JointModelPY": "prismatic",
    "JointModelPZ": "prismatic",
    "JointModelPrismaticUnaligned": "prismatic",
}

UNITS = {"revolute": "rad", "continuous": "rad", "prismatic": "m"}


@dataclass(frozen=True)
class JointInfo:
    """One actuated joint. Limits in [rad] or [m]; mass of its child body [kg]."""

    name: str
    type: str
    lower: float
    upper: float
    velocity_limit: float
    mass: float

    @property
    def unit(self) -> str:
        return UNITS[self.type]


# ----------------------------------------------------------------- example-robot-data


def _erd_share_dir() -> Path | None:
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        parts = Path(str(f)).parts
        if "example-robot-data" in parts and str(f).endswith(".urdf"):
            located = Path(str(f.locate()))
            i = len(parts) - 1 - parts[::-1].index("example-robot-data")
            return located.parents[len(parts) - i - 1]
    return None


@lru_cache(maxsize=1)
def example_robot_data_urdfs() -> dict[str, Path]:
    """Name -> URDF path of every robot shipped by the installed example-robot-data.

    The name is the file stem without a ``_robot`` suffix (``ur5_robot.urdf`` ->
    ``ur5``); stems that occur in several folders get the folder as prefix.
    """
    share = _erd_share_dir()
    if share is None:
        return {}
    paths = sorted((share / "example-robot-data" / "robots").glob("*/*/*.urdf"))
    short: dict[str, list[Path]] = {}
    for p in paths:
        short.setdefault(p.stem.removesuffix("_robot"), []).append(p)
    out: dict[str, Path] = {}
    for stem, ps in short.items():
        if len(ps) == 1:
            out[stem] = ps[0]
            continue
        for p in ps:  # 'ur3.urdf' beside 'ur3_robot.urdf': keep the full stems
            same_stem = [o for o in paths if o.stem == p.stem]
            key = (
                p.stem
                if len(same_stem) == 1
                else (f"{p.parents[1].name.removesuffix('_description')}/{p.stem}")
            )
            out[key] = p
    return dict(sorted(out.items()))


def example_robot_data_package_dir() -> Path | None:
    """The folder that ``package://example-robot-data/...`` mesh paths are relative to."""
    return _erd_share_dir()


# ----------------------------------------------------------------- URDF checks


def _resolve_mesh(filename: str, urdf: Path, package_dirs: list[Path]) -> Path | None:
    if filename.startswith("package://"):
        rel = filename[len("package://") :]
        for d in package_dirs:
            if (d / rel).is_file():
                return d / rel
        return None
    if filename.startswith("file://"):
        filename = filename[len("file://") :]
    p = Path(filename)
    if not p.is_absolute():
        p = urdf.parent / p
    return p if p.is_file() else None


def check_urdf(urdf: Path, package_dirs: list[Path], field: str = "robot.urdf"):
    """Parse ``urdf`` with yourdfpy and return it, or raise a clear :class:`RobotError`.

    Catches: missing file, malformed or empty XML, an invalid model (unknown
    links, a joint without limits, ...) and a visual mesh that does not exist.
    """
    import yourdfpy
    from lxml import etree

    if not urdf.is_file():
        raise RobotError(f"URDF file not found: {urdf}", field)
    try:
        robot = yourdfpy.URDF.load(
            str(urdf), load_meshes=False, build_scene_graph=False, build_collision_scene_graph=False
        )
    except etree.XMLSyntaxError as exc:
        raise RobotError(f"URDF {urdf} is not valid XML: {exc}", field) from None
    except Exception as exc:  # yourdfpy raises bare ValueErrors for broken trees
        raise RobotError(f"URDF {urdf} cannot be parsed: {exc}", field) from None
    if not robot.validate():
        raise RobotError(
            f"URDF {urdf} is not a valid robot model: {'; '.join(robot.errors)}", field
        )
    for link in robot.robot.links:
        for visual in link.visuals:
            mesh = visual.geometry.mesh if visual.geometry is not None else None
            if mesh is not None and _resolve_mesh(mesh.filename, urdf, package_dirs) is None:
                searched = ", ".join(str(d) for d in package_dirs) or "(no package dirs)"
                raise RobotError(
                    f"mesh '{mesh.filename}' of link '{link.name}' in {urdf} not found "
                    f"(relative paths are taken from the URDF's folder; package:// paths "
                    f"are searched in {searched})",
                    field,
                )
    return robot


def _build_pinocchio(urdf: Path, field: str) -> pin.Model:
    """buildModelFromUrdf, with the C++ reason (printed on fd 2) put in the error."""
    with tempfile.TemporaryFile(mode="w+b") as err:
        saved = os.dup(2)
        os.dup2(err.fileno(), 2)
        try:
            model = pin.buildModelFromUrdf(str(urdf))
            failure = None
        except (ValueError, RuntimeError) as exc:
            failure = exc
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        if failure is not None:
            err.seek(0)
            reason = err.read().decode(errors="replace").strip() or str(failure)
            raise RobotError(f"Pinocchio cannot load {urdf}: {reason}", field) from None
    return model


# ----------------------------------------------------------------- the robot


class Robot:
    """A fixed-base robot with n actuated 1-DoF joints.

    Attributes:
        model: Pinocchio model of the actuated joints (others locked).
        joints: One :class:`JointInfo` per actuated joint, in control order.
        urdf: Path of the URDF.
        package_dirs: Where ``package://`` paths are resolved (for meshes).
    """

    def __init__(
        self,
        urdf: str | Path,
        joints: list[str] | None = None,
        locked: dict[str, float] | None = None,
        package_dirs: list[Path] | None = None,
        field: str = "robot.urdf",
    ):
        self.urdf = Path(urdf).resolve()
        self.package_dirs = [Path(p) for p in (package_dirs or [])]
        parsed = check_urdf(self.urdf, self.package_dirs, field)
        full = _build_pinocchio(self.urdf, field)
        mimic = {j.name for j in parsed.robot.joints if j.mimic is not None}
        self.full_model = full
        self.model, self.joints = self._reduce(full, joints, locked or {}, mimic)
        self.data = self.model.createData()
        self.n = self.model.nv
        self._idx_q = np.array([self.model.joints[i].idx_q for i in range(1, self.model.njoints)])
        self._continuous = np.array([j.type == "continuous" for j in self.joints])

    @classmethod
    def from_config(cls, cfg) -> Robot:
        """Build the robot of a :class:`~voltage_asmc.config.Config`."""
        rc = cfg.robot
        if rc.example_robot_data is not None:
            urdfs = example_robot_data_urdfs()
            if rc.example_robot_data not in urdfs:
                names = ", ".join(urdfs) or "(example-robot-data is not installed)"
                raise RobotError(
                    f"unknown example-robot-data robot '{rc.example_robot_data}'. "
                    f"Available: {names}",
                    "robot.example_robot_data",
                    cfg.source,
                )
            path = urdfs[rc.example_robot_data]
            pkg = [example_robot_data_package_dir()]
            field = "robot.example_robot_data"
        else:
            path = cfg.resolve_path(rc.urdf)
            pkg = [path.parent, *path.parents[:3]]
            field = "robot.urdf"
        try:
            return cls(path, rc.joints, rc.locked, pkg, field=field)
        except RobotError as exc:
            raise exc.with_file(cfg.source) if cfg.source else exc from None

    @staticmethod
    def _reduce(full: pin.Model, names, locked, mimic) -> tuple[pin.Model, list[JointInfo]]:
        movable = [full.names[i] for i in range(1, full.njoints)]
        types = {full.names[i]: full.joints[i].shortname() for i in range(1, full.njoints)}
        listing = ", ".join(f"{m} ({_JOINT_TYPES.get(types[m], types[m])})" for m in movable)
        for jn, t in types.items():
            if t in ("JointModelFreeFlyer", "JointModelPlanar", "JointModelSpherical"):
                raise RobotError(
                    f"joint '{jn}' is a {t.removeprefix('JointModel')} joint (floating base or "
                    f"multi-DoF); only revolute, continuous and prismatic joints can be actuated. "
                    f"Joints: {listing}",
                    "robot.joints",
                )
        chosen = list(movable) if names is None else list(names)
        for jn in chosen:
            if jn not in types:
                raise RobotError(
                    f"unknown joint '{jn}'. Joints available: {listing}", "robot.joints"
                )
            if jn in mimic:
                raise RobotError(
                    f"joint '{jn}' is a mimic joint and cannot be actuated; choose the "
                    f"actuated joints with 'robot.joints' (and lock the rest). Joints: {listing}",
                    "robot.joints",
                )
            if types[jn] not in _JOINT_TYPES:
                raise RobotError(
                    f"joint '{jn}' has type {types[jn]}; supported: revolute, continuous, "
                    f"prismatic. Joints: {listing}",
                    "robot.joints",
                )
        if len(set(chosen)) != len(chosen):
            raise RobotError(f"joint names repeat in {chosen}", "robot.joints")
        for jn in locked:
            if jn not in types:
                raise RobotError(
                    f"unknown joint '{jn}'. Joints available: {listing}", "robot.locked"
                )
            if jn in chosen:
                raise RobotError(f"joint '{jn}' is both actuated and locked", "robot.locked")
        q_lock = pin.neutral(full)
        for jn, val in locked.items():
            j = full.joints[full.getJointId(jn)]
            if j.nq == 2:
                q_lock[j.idx_q : j.idx_q + 2] = np.cos(val), np.sin(val)
            else:
                q_lock[j.idx_q] = val
        lock_ids = [full.getJointId(jn) for jn in movable if jn not in chosen]
        model = pin.buildReducedModel(full, lock_ids, q_lock) if lock_ids else pin.Model(full)
        order = [model.getJointId(jn) for jn in chosen]
        if order != list(range(1, model.njoints)):
            # Pinocchio orders joints by the tree; the control order must match it
            # so that q, D(q), ... are indexed the same everywhere.
            tree = [model.names[i] for i in range(1, model.njoints)]
            raise RobotError(
                f"list the actuated joints in the kinematic-tree order {tree}, got {chosen}",
                "robot.joints",
            )
        infos = []
        for jid in order:
            j = model.joints[jid]
            kind = _JOINT_TYPES[j.shortname()]
            lo, hi = (-np.inf, np.inf)
            if kind != "continuous":
                lo = float(model.lowerPositionLimit[j.idx_q])
                hi = float(model.upperPositionLimit[j.idx_q])
            infos.append(
                JointInfo(
                    name=model.names[jid],
                    type=kind,
                    lower=lo,
                    upper=hi,
                    velocity_limit=float(model.velocityLimit[j.idx_v]),
                    mass=float(model.inertias[jid].mass),
                )
            )
        return model, infos

    # ------------------------------------------------------------- configuration

    @property
    def names(self) -> list[str]:
        return [j.name for j in self.joints]

    @property
    def has_continuous(self) -> bool:
        return bool(self._continuous.any())

    def pin_q(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of joint coordinates q (angles for continuous joints)."""
        if not self.has_continuous:
            return q
        out = np.empty(self.model.nq)
        for i, idx in enumerate(self._idx_q):
            if self._continuous[i]:
                out[idx], out[idx + 1] = np.cos(q[i]), np.sin(q[i])
            else:
                out[idx] = q[i]
        return out

    # ------------------------------------------------------------- dynamics (eq. 1)

    def inertia(self, q: np.ndarray) -> np.ndarray:
        """D(q) [kg m^2 | kg], symmetric, from CRBA (includes ``model.armature``)."""
        return pin.crba(self.model, self.data, self.pin_q(q)).copy()

    def nonlinear(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """C(q, q_dot) q_dot + G(q) [N m | N] from ``nonLinearEffects``."""
        return pin.nonLinearEffects(self.model, self.data, self.pin_q(q), q_dot).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q) [N m | N] from ``computeGeneralizedGravity``."""
        return pin.computeGeneralizedGravity(self.model, self.data, self.pin_q(q)).copy()

    def coriolis(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """Pinocchio's Coriolis matrix C(q, q_dot) (D_dot - 2C is skew-symmetric)."""
        return pin.computeCoriolisMatrix(self.model, self.data, self.pin_q(q), q_dot).copy()

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy [J]."""
        return float(pin.computePotentialEnergy(self.model, self.data, self.pin_q(q)))

    def forward_dynamics(self, q: np.ndarray, q_dot: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q_ddot from ABA: (D + diag(armature)) q_ddot = tau - C q_dot - G."""
        return pin.aba(self.model, self.data, self.pin_q(q), q_dot, tau).copy()

    def describe(self) -> str:
        """A short multi-line description (for ``voltage-asmc validate``)."""
        lines = [
            f"robot {self.model.name or self.urdf.stem} ({self.urdf}), {self.n} actuated joints:"
        ]
        for j in self.joints:
            lines.append(
                f"  {j.name:<24} {j.type:<10} limits [{j.lower:g}, {j.upper:g}] {j.unit}, "
                f"child mass {j.mass:.4g} kg"
            )
        return "\n".join(lines)


def fixed_base_robots() -> dict[str, dict]:
    """example-robot-data robots that load in Pinocchio as fixed-base arms: only
    1-DoF joints and at most two branches (an arm, possibly with a two-finger
    gripper). name -> {"joints": [...], "mimic": [...]}: mimic joints must be
    left out of ``robot.joints`` (they are locked)."""
    import xml.etree.ElementTree as ET

    found = {}
    for name, path in example_robot_data_urdfs().items():
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError:
            continue
        mimic = [j.get("name") for j in root.iter("joint") if j.find("mimic") is not None]
        try:
            model = _build_pinocchio(path, "robot.example_robot_data")
        except RobotError:
            continue
        kinds = [model.joints[i].shortname() for i in range(1, model.njoints)]
        parents = {model.parents[i] for i in range(1, model.njoints)}
        leaves = [i for i in range(1, model.njoints) if i not in parents]
        if len(kinds) >= 2 and all(k in _JOINT_TYPES for k in kinds) and len(leaves) <= 2:
            found[name] = {
                "joints": [model.names[i] for i in range(1, model.njoints)],
                "mimic": mimic,
            }
    return found
