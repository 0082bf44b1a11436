"""The PyBullet tabletop: blocks on a table under real rigid-body physics, one RGB-D camera.

Each environment owns its own DIRECT-mode client (never a GUI, never the global connection).
A placement asks the environment's placer (spg.world.placer; by default it teleports the block
a hair above its target, spg.robot has an arm) to bring the block there, then steps the physics
until everything is at rest; resting bodies are then put to sleep (as Bullet itself does after a while), so a later
placement only simulates the bodies it touches. `stability_check` wakes everything to confirm
that a structure really stands.
"""

from __future__ import annotations

import dataclasses
import math
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, Iterator, Sequence

import numpy as np

from spg.core.types import BlockSpec, ObjectState, Pose, Scene, Vec3
from spg.lang.builder import PlaceOutcome
from spg.world.assets import AssetFiles, BlockFactory, check_block, ensure_assets
from spg.world.config import CameraConfig, WorldConfig
from spg.world.geometry import Camera
from spg.world.placer import Placer, TeleportPlacer

TABLE_RGBA = (0.72, 0.56, 0.38, 1.0)
TABLE_HEIGHT = 0.7
LIGHT_DIRECTION = (0.4, -0.6, 1.0)


@dataclass(frozen=True)
class PhysicsConfig:
    """Physics tuning of the tabletop.

    The defaults keep a tower of 20 cubes, a pyramid of 10 (100 blocks) and a boundary of 10
    standing (tests/world/test_world_fidelity.py). Two solver sub-steps per 1/240 s step are what
    makes tall towers stand: with one, a column of 15 sways apart while blocks land on it.

    Parameters: `solver_iterations` sequential-impulse iterations per sub-step; `sub_steps`
    solver sub-steps per time step; `friction`, `spinning_friction` Coulomb coefficients;
    `restitution` bounciness (0: none); `block_mass` kg; `contact_breaking_threshold` m;
    `rest_speed` m/s below which a block is at rest; `check_every`, `min_steps` steps between
    rest checks and before the first; `drop_gap` m above the target a teleported block starts;
    `fall_tolerance`, `disturb_tolerance` in block edges: how far a placed block may end from its
    target, and an earlier one may move, before the placement counts as failed.
    """

    solver_iterations: int = 100
    sub_steps: int = 2
    friction: float = 0.8
    spinning_friction: float = 0.001
    restitution: float = 0.0
    block_mass: float = 0.1
    contact_breaking_threshold: float = 0.0005
    rest_speed: float = 0.002
    check_every: int = 4
    min_steps: int = 8
    drop_gap: float = 0.0005
    fall_tolerance: float = 0.25
    disturb_tolerance: float = 0.1


def closeup_camera(
    center: Vec3,
    extent: float,
    base: CameraConfig = CameraConfig(),
    width: int | None = None,
    height: int | None = None,
    margin: float = 1.3,
) -> CameraConfig:
    """A camera looking at `center` from the base camera's direction, framing `extent` metres."""
    direction = np.subtract(base.eye, base.target)
    direction /= np.linalg.norm(direction)
    half_fov = math.radians(base.fov_deg) / 2.0
    distance = max(margin * extent / 2.0 / math.tan(half_fov), 0.15)
    eye = np.asarray(center, float) + direction * distance
    return dataclasses.replace(
        base,
        eye=_vec3(eye),
        target=_vec3(center),
        width=width or base.width,
        height=height or base.height,
    )


def _yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


class TabletopEnv:
    """A simulated tabletop with blocks: reset, observe, place, render (gymnasium-style)."""

    def __init__(
        self,
        config: WorldConfig = WorldConfig(),
        physics: PhysicsConfig = PhysicsConfig(),
        assets: AssetFiles | None = None,
        placer: Placer | None = None,
    ) -> None:
        """`placer` brings blocks to their targets (default: teleporting, spg.world.placer)."""
        from spg.world.bullet import connect_direct, import_pybullet

        pb = import_pybullet()

        self._pb = pb
        self.config = config
        self.physics = physics
        self.camera = Camera(config.camera)
        self._assets = assets or ensure_assets()
        self.client: int | None = connect_direct(pb)
        self.seed = 0
        self.specs: tuple[BlockSpec, ...] = ()
        self._bodies: dict[int, int] = {}
        self._objects: dict[int, int] = {}
        self._placed: list[int] = []
        self._factory: BlockFactory | None = None
        self._static: tuple[int, int] = (-1, -1)
        self.steps_simulated = 0
        self.resets = 0
        self.placer: Placer = placer or TeleportPlacer()
        self.step_hook: Callable[[TabletopEnv], None] | None = None
        """Called after every simulated step (e.g. a 3-D replay recorder); placers set it on attach."""

    # ----- lifecycle -----
    def __enter__(self) -> TabletopEnv:
        """Use as a context manager; closed on exit."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the client."""
        self.close()

    def close(self) -> None:
        """Disconnect the physics client (idempotent)."""
        if self.client is not None:
            self._pb.disconnect(physicsClientId=self.client)
            self.client = None

    def _cid(self) -> int:
        """The live client id, or a clear error after close()."""
        if self.client is None:
            raise RuntimeError("TabletopEnv is closed")
        return self.client

    def reset(self, seed: int, blocks: Sequence[BlockSpec]) -> Scene:
        """Empty the world, lay the table and the given blocks, let them settle; the initial scene.

        The physics is deterministic; `seed` is only recorded (gymnasium-style signature).
        """
        pb, cid, ph = self._pb, self._cid(), self.physics
        ids = [b.id for b in blocks]
        if len(set(ids)) != len(ids):
            raise ValueError("block ids must be unique")
        for b in blocks:
            check_block(b.color, b.shape)
        pb.resetSimulation(physicsClientId=cid)
        pb.setGravity(0.0, 0.0, -9.81, physicsClientId=cid)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=self.config.time_step,
            numSolverIterations=ph.solver_iterations,
            numSubSteps=ph.sub_steps,
            contactBreakingThreshold=ph.contact_breaking_threshold,
            physicsClientId=cid,
        )
        self.seed = seed
        self.resets += 1
        self.specs = tuple(blocks)
        self._placed = []
        self._static = self._build_table()
        factory = BlockFactory(cid, self.config.edge, self._assets, ph.block_mass)
        self._factory = factory
        self._bodies = {}
        for b in blocks:
            body = factory.create(b.color, b.shape, b.position, _yaw_quat(b.yaw))
            pb.changeDynamics(
                body,
                -1,
                lateralFriction=ph.friction,
                spinningFriction=ph.spinning_friction,
                rollingFriction=0.0,
                restitution=ph.restitution,
                activationState=pb.ACTIVATION_STATE_ENABLE_SLEEPING,
                physicsClientId=cid,
            )
            self._bodies[b.id] = body
        self._objects = {body: oid for oid, body in self._bodies.items()}
        self.placer.attach(self)
        self.settle()
        return self.observe()

    def _build_table(self) -> tuple[int, int]:
        """A static table (top at z=0) and an invisible static floor below it; their body ids."""
        pb, cid, c = self._pb, self._cid(), self.config
        half = [c.table_half_x, c.table_half_y, TABLE_HEIGHT / 2.0]
        table = pb.createMultiBody(
            0.0,
            pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=cid),
            pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=TABLE_RGBA, physicsClientId=cid),
            [0.0, 0.0, -TABLE_HEIGHT / 2.0],
            physicsClientId=cid,
        )
        floor_half = [4.0, 4.0, 0.01]  # catches blocks pushed off the table; not drawn (rendering speed)
        floor = pb.createMultiBody(
            0.0,
            pb.createCollisionShape(pb.GEOM_BOX, halfExtents=floor_half, physicsClientId=cid),
            -1,
            [0.0, 0.0, -TABLE_HEIGHT - 0.01],
            physicsClientId=cid,
        )
        for body in (table, floor):
            pb.changeDynamics(
                body, -1, lateralFriction=self.physics.friction, restitution=0.0, physicsClientId=cid
            )
        return table, floor

    # ----- state -----
    @property
    def placed(self) -> tuple[int, ...]:
        """Ids of the blocks placed since reset, in placement order."""
        return tuple(self._placed)

    def body_of(self, obj_id: int) -> int:
        """The PyBullet body id of an object id."""
        try:
            return self._bodies[obj_id]
        except KeyError:
            raise KeyError(f"no block with id {obj_id} in the scene") from None

    def object_of(self, body: int) -> int:
        """The object id of a PyBullet body id (-1 if the body is not a block)."""
        return self._objects.get(body, -1)

    def pose(self, obj_id: int) -> Pose:
        """An object's current world pose."""
        pos, orn = self._pb.getBasePositionAndOrientation(self.body_of(obj_id), physicsClientId=self._cid())
        qx, qy, qz, qw = (float(v) for v in orn)
        return Pose(_vec3(pos), (qx, qy, qz, qw))

    def position(self, obj_id: int) -> Vec3:
        """An object's current centre."""
        return self.pose(obj_id).position

    def observe(self) -> Scene:
        """Every object's attributes, box (projected from its actual pose) and pose, in scene order."""
        e = self.config.edge
        out = []
        for spec in self.specs:
            pose = self.pose(spec.id)
            box = self.camera.box_of_block(pose.position, e, pose.orientation)
            out.append(ObjectState(spec.id, spec.color, spec.shape, box, pose))
        return Scene(tuple(out))

    # ----- physics -----
    def _at_rest(self) -> bool:
        """Whether every block moves slower than the rest speed (tips of spinning blocks included)."""
        pb, cid = self._pb, self._cid()
        limit, arm = self.physics.rest_speed, self.config.edge / 2.0
        for body in self._bodies.values():
            v, w = pb.getBaseVelocity(body, physicsClientId=cid)
            if (
                max(abs(v[0]), abs(v[1]), abs(v[2])) > limit
                or arm * max(abs(w[0]), abs(w[1]), abs(w[2])) > limit
            ):
                return False
        return True

    def settle(self, max_steps: int | None = None) -> int:
        """Step until all blocks are at rest (or the cap), then let them sleep; the steps taken."""
        pb, cid, ph = self._pb, self._cid(), self.physics
        cap = self.config.settle_steps if max_steps is None else max_steps
        steps = 0
        while steps < cap:
            for _ in range(min(ph.check_every, cap - steps)):
                pb.stepSimulation(physicsClientId=cid)
                self.steps_simulated += 1
                if self.step_hook is not None:
                    self.step_hook(self)
            steps += min(ph.check_every, cap - steps)
            if steps >= ph.min_steps and self._at_rest():
                break
        for body in self._bodies.values():
            pb.changeDynamics(body, -1, activationState=pb.ACTIVATION_STATE_SLEEP, physicsClientId=cid)
        return steps

    def step(self) -> None:
        """One physics time step (config.time_step s), e.g. while a robot arm moves."""
        self._pb.stepSimulation(physicsClientId=self._cid())
        self.steps_simulated += 1
        if self.step_hook is not None:
            self.step_hook(self)

    def _wake(self, body: int) -> None:
        """Wake a body so the next steps simulate it."""
        self._pb.changeDynamics(
            body, -1, activationState=self._pb.ACTIVATION_STATE_WAKE_UP, physicsClientId=self._cid()
        )

    def stability_check(self, seconds: float = 1.0) -> float:
        """Wake every block, simulate `seconds`, settle; the largest displacement of a placed block (m)."""
        before = {i: np.array(self.position(i)) for i in self._placed}
        for body in self._bodies.values():
            self._wake(body)
        n = int(round(seconds / self.config.time_step))
        for _ in range(n):
            self.step()
        self.settle()
        return max(
            (float(np.linalg.norm(np.array(self.position(i)) - p)) for i, p in before.items()), default=0.0
        )

    def _blocker(self, obj_id: int, target: Vec3) -> int | None:
        """The object id of a block already occupying the target cell, if any."""
        half = 0.4 * self.config.edge
        lo = [target[0] - half, target[1] - half, target[2] - half]
        hi = [target[0] + half, target[1] + half, target[2] + half]
        for body, _link in self._pb.getOverlappingObjects(lo, hi, physicsClientId=self._cid()) or ():
            oid = self._objects.get(body)
            if oid is not None and oid != obj_id:
                return oid
        return None

    def block_body_at(self, point: Vec3, half: float | None = None) -> int | None:
        """The PyBullet body of the block at `point` (m): what a gripper closing there would hold.

        A physics query, not a lookup: the blocks whose collision bounds overlap a cube of
        half-side `half` (default a fifth of an edge) around the point; of those, the one whose
        bounds' centre is nearest. None: no block is there.
        """
        pb, cid = self._pb, self._cid()
        h = 0.2 * self.config.edge if half is None else half
        lo = [point[0] - h, point[1] - h, point[2] - h]
        hi = [point[0] + h, point[1] + h, point[2] + h]
        best: tuple[float, int] | None = None
        for body, _link in pb.getOverlappingObjects(lo, hi, physicsClientId=cid) or ():
            if body not in self._objects:
                continue  # the table, the floor, a robot's links
            a, b = pb.getAABB(body, physicsClientId=cid)
            centre = [(a[i] + b[i]) / 2.0 for i in range(3)]
            d = math.dist(centre, point)
            if best is None or d < best[0]:
                best = (d, body)
        return None if best is None else best[1]

    def teleport(self, obj_id: int, position: Vec3) -> None:
        """Reset a block's pose to `position` (yaw 0), at rest, and wake it (no physics in between)."""
        pb, cid, body = self._pb, self._cid(), self.body_of(obj_id)
        pb.resetBasePositionAndOrientation(body, list(position), [0.0, 0.0, 0.0, 1.0], physicsClientId=cid)
        pb.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=cid)
        self._wake(body)

    def place(self, obj_id: int, target: Vec3) -> PlaceOutcome:
        """Have the placer bring a block (yaw 0) to `target`, let the physics settle, report whether it stands."""
        e, ph = self.config.edge, self.physics
        self.body_of(obj_id)
        if obj_id in self._placed:
            self._placed.remove(obj_id)
        self._placed.append(obj_id)
        if target[2] < e / 2.0 - 1e-3:
            return PlaceOutcome(self.position(obj_id), False, "below the table top: not placed")
        blocker = self._blocker(obj_id, target)
        if blocker is not None:
            return PlaceOutcome(
                self.position(obj_id), False, f"the target is occupied by block {blocker}: not placed"
            )
        others = {i: np.array(self.position(i)) for i in self._placed if i != obj_id}
        self.placer.carry(self, obj_id, target)
        self.settle()
        final = self.position(obj_id)
        miss = math.dist(final, target)
        if miss > ph.fall_tolerance * e:
            return PlaceOutcome(
                final, False, f"fell: came to rest {miss:.3f} m from its target (nothing holds it there)"
            )
        moved = [
            i
            for i, p in others.items()
            if np.linalg.norm(np.array(self.position(i)) - p) > ph.disturb_tolerance * e
        ]
        if moved:
            return PlaceOutcome(final, False, "disturbed placed block(s) " + ", ".join(map(str, moved)))
        return PlaceOutcome(final, True, "")

    # ----- rendering -----
    @contextmanager
    def shape_swapped(self, obj_id: int, shape: str) -> Iterator[None]:
        """Inside the block: block `obj_id` is drawn as a `shape` block of its colour, at its pose.

        A counterfactual for rendering only (no physics step may run inside): the block's body is
        moved out of sight and a drawn-only body of the other shape takes its exact pose; on exit
        the body is back where it was, at rest, and the drawn one is gone. Rendering the scene
        both ways tells whether a block's shape shows in the image at all (spg.perception).
        """
        pb, cid, body = self._pb, self._cid(), self.body_of(obj_id)
        spec = next(s for s in self.specs if s.id == obj_id)
        check_block(spec.color, shape)
        if self._factory is None:
            raise RuntimeError("TabletopEnv.shape_swapped needs a scene: call reset first")
        pose = self.pose(obj_id)
        pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=cid)
        stand_in = self._factory.create(spec.color, shape, pose.position, pose.orientation, collide=False)
        pb.resetBasePositionAndOrientation(body, [0.0, 0.0, -50.0], orn, physicsClientId=cid)
        try:
            yield
        finally:
            pb.removeBody(stand_in, physicsClientId=cid)
            pb.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=cid)
            pb.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=cid)
            pb.changeDynamics(body, -1, activationState=pb.ACTIVATION_STATE_SLEEP, physicsClientId=cid)

    def render(
        self,
        width: int | None = None,
        height: int | None = None,
        camera: CameraConfig | None = None,
        shadow: bool = False,
        light_direction: tuple[float, float, float] = LIGHT_DIRECTION,
        window: tuple[int, int, int, int] | None = None,
        hide: Sequence[int] = (),
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """RGB (HxWx3 uint8), depth (HxW float32, metres along the view axis), instance mask (object ids, -1).

        TinyRenderer, headless. Shadows look nicer but take about twice as long.
        `light_direction`: the direction towards the light (world frame, any length).
        `window` = (column0, row0, column1, row1) of the full image (ends excluded): render only
        those pixels (the cost is about proportional to the pixels drawn).
        `hide`: PyBullet bodies whose pixels read as background (depth at the far plane, RGB black):
        a robot filtering its own body out of its camera image (what it occludes stays unseen).
        """
        pb = self._pb
        cfg = camera or self.config.camera
        cfg = dataclasses.replace(cfg, width=width or cfg.width, height=height or cfg.height)
        view, proj = Camera(cfg).pybullet_matrices(window)
        out_w, out_h = (
            (cfg.width, cfg.height) if window is None else (window[2] - window[0], window[3] - window[1])
        )
        w, h, rgba, zbuf, seg = pb.getCameraImage(
            out_w,
            out_h,
            viewMatrix=view,
            projectionMatrix=proj,
            renderer=pb.ER_TINY_RENDERER,
            lightDirection=list(light_direction),
            shadow=int(shadow),
            physicsClientId=self._cid(),
        )
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()
        z = np.asarray(zbuf, dtype=np.float64).reshape(h, w)
        depth = (cfg.far * cfg.near / (cfg.far - (cfg.far - cfg.near) * z)).astype(np.float32)
        seg_arr = np.asarray(seg, dtype=np.int64).reshape(h, w)
        if hide:
            own = np.isin(seg_arr & ((1 << 24) - 1), np.asarray(list(hide), dtype=np.int64))
            depth[own] = cfg.far
            rgb[own] = 0
        lut_keys = np.array(list(self._objects), dtype=np.int64)
        mask = np.full((h, w), -1, dtype=np.int64)
        if lut_keys.size:
            lut = np.full(int(max(lut_keys.max(), seg_arr.max(), 0)) + 1, -1, dtype=np.int64)
            lut[lut_keys] = list(self._objects.values())
            valid = seg_arr >= 0
            mask[valid] = lut[seg_arr[valid]]
        return rgb, depth, mask


def _vec3(values: Sequence[float] | np.ndarray) -> Vec3:
    """Three numbers (m) as a Vec3."""
    x, y, z = (float(v) for v in values)
    return (x, y, z)
