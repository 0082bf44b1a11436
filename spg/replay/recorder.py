"""Log a TabletopEnv to a rerun recording, step by simulated step.

Entities: `world/blocks/<object id>` a box of the block's edge and colour, moved by a
Transform3D; `world/bodies/<body>/link<i>` every link of every other body (the table, the floor,
a robot arm), moved likewise, with its visual shapes below it (`visual<k>`: a box, or the mesh
file as an Asset3D). The timeline `sim_time` is the simulated time (s). Only what moved more
than `tolerance` since it was last logged is logged again, so a long build stays a small file.
The recording is written to a temporary file and renamed over the target by `close()`.
"""

from __future__ import annotations

import os
import tempfile
import weakref
from pathlib import Path
from types import ModuleType
from typing import Sequence

import numpy as np

from spg.core.errors import BadInputError
from spg.world.bullet import import_pybullet
from spg.world.tabletop import TabletopEnv

REPLAY_SUFFIX = ".rrd"
INSTALL_HINT = "pip install 'spg[replay]' (or: pip install rerun-sdk)"
TIMELINE = "sim_time"
Pose = tuple[tuple[float, ...], tuple[float, ...]]


def import_rerun() -> ModuleType:
    """The rerun SDK, or a BadInputError (exit 2) saying how to install it."""
    try:
        import rerun
    except ImportError:
        raise BadInputError(f"--replay needs the rerun SDK, which is not installed: {INSTALL_HINT}") from None
    return rerun


def check_replay_path(path: Path) -> Path:
    """`path` if it ends in .rrd and the rerun SDK is installed, else a BadInputError naming the flag."""
    if path.suffix.lower() != REPLAY_SUFFIX:
        raise BadInputError(f"--replay {path}: the file must end in {REPLAY_SUFFIX} (a rerun recording)")
    import_rerun()
    return path


class ReplayRecorder:
    """A TabletopEnv step hook that logs the scene to a rerun recording at `path` (.rrd).

    `every`: log every `every`-th simulated step (1: each one); `tolerance` (m, and quaternion
    components) a pose must change by to be logged again.
    """

    def __init__(self, path: Path, every: int = 1, tolerance: float = 1e-4) -> None:
        rr = import_rerun()
        self.path = Path(check_replay_path(path))
        self.every = every
        self.tolerance = tolerance
        self._rr = rr
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.", suffix=REPLAY_SUFFIX)
        os.close(fd)
        self._tmp = Path(name)
        # nothing half-written is left behind when the run fails before close()
        self._cleanup = weakref.finalize(self, self._tmp.unlink, missing_ok=True)
        self._rec = rr.RecordingStream("spg")
        self._rec.save(self._tmp)
        self._rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self._reset_seen = -1
        self._last: dict[str, Pose] = {}
        self._calls = 0
        self.steps_logged = 0

    def __call__(self, env: TabletopEnv) -> None:
        """Log what moved in `env` since the last call (every `every` calls)."""
        self._calls += 1
        if self._calls % self.every and env.resets == self._reset_seen:
            return
        rec = self._rec
        rec.set_time(TIMELINE, duration=env.steps_simulated * env.config.time_step)
        if env.resets != self._reset_seen:
            self._new_scene(env)
        pb, cid = import_pybullet(), env.client
        for spec in env.specs:
            pos, orn = pb.getBasePositionAndOrientation(env.body_of(spec.id), physicsClientId=cid)
            self._move(f"world/blocks/{spec.id}", (tuple(pos), tuple(orn)))
        for body in self._others(env):
            for link, pose in _link_frames(pb, cid, body).items():
                self._move(f"world/bodies/{body}/link{link}", pose)
        self.steps_logged += 1

    def close(self) -> Path:
        """Flush the recording and rename it over `path`; the path written."""
        self._rec.flush()
        self._rec.disconnect()
        os.replace(self._tmp, self.path)
        self._cleanup.detach()
        return self.path

    # ----- internals -----
    def _others(self, env: TabletopEnv) -> list[int]:
        """Every body in the client that is not a block (the table, the floor, an arm)."""
        pb, cid = import_pybullet(), env.client
        blocks = {env.body_of(s.id) for s in env.specs}
        bodies = [
            pb.getBodyUniqueId(i, physicsClientId=cid) for i in range(pb.getNumBodies(physicsClientId=cid))
        ]
        return [b for b in bodies if b not in blocks]

    def _move(self, entity: str, pose: Pose) -> None:
        """Log the entity's transform if it moved more than the tolerance since last logged."""
        last = self._last.get(entity)
        if (
            last is not None
            and max(
                np.max(np.abs(np.subtract(pose[0], last[0]))), np.max(np.abs(np.subtract(pose[1], last[1])))
            )
            < self.tolerance
        ):
            return
        self._last[entity] = pose
        self._rec.log(entity, self._rr.Transform3D(translation=pose[0], quaternion=pose[1]))

    def _new_scene(self, env: TabletopEnv) -> None:
        """After a reset: clear what was logged and log every body's geometry anew."""
        rr, rec = self._rr, self._rec
        pb, cid = import_pybullet(), env.client
        rec.log("world/blocks", rr.Clear(recursive=True))
        rec.log("world/bodies", rr.Clear(recursive=True))
        self._last = {}
        self._reset_seen = env.resets
        half = env.config.edge / 2
        for spec in env.specs:
            rgba = pb.getVisualShapeData(env.body_of(spec.id), physicsClientId=cid)[0][7]
            rec.log(
                f"world/blocks/{spec.id}",
                rr.Boxes3D(
                    half_sizes=[[half] * 3],
                    colors=[_rgba8(rgba)],
                    labels=[f"{spec.color} {spec.shape} {spec.id}"],
                ),
            )
        for body in self._others(env):
            for k, shape in enumerate(pb.getVisualShapeData(body, physicsClientId=cid)):
                link, kind, dims, mesh, local_pos, local_orn, rgba = shape[1:8]
                entity = f"world/bodies/{body}/link{link}/visual{k}"
                if kind == pb.GEOM_BOX:
                    rec.log(entity, rr.Transform3D(translation=local_pos, quaternion=local_orn))
                    rec.log(entity, rr.Boxes3D(half_sizes=[np.array(dims) / 2], colors=[_rgba8(rgba)]))
                elif kind == pb.GEOM_MESH and Path(mesh.decode()).is_file():
                    rec.log(entity, rr.Transform3D(translation=local_pos, quaternion=local_orn, scale=dims))
                    rec.log(entity, rr.Asset3D(path=mesh.decode()))


def _link_frames(pb: ModuleType, cid: int | None, body: int) -> dict[int, Pose]:
    """World poses of a body's link frames (the URDF frames its visual shapes are given in); -1 the base."""
    com, orn = pb.getBasePositionAndOrientation(body, physicsClientId=cid)
    inertial = pb.getDynamicsInfo(body, -1, physicsClientId=cid)[3:5]
    base = pb.multiplyTransforms(com, orn, *pb.invertTransform(*inertial))
    out: dict[int, Pose] = {-1: (tuple(base[0]), tuple(base[1]))}
    n = pb.getNumJoints(body, physicsClientId=cid)
    if n:
        states = pb.getLinkStates(body, list(range(n)), computeForwardKinematics=True, physicsClientId=cid)
        for link, s in enumerate(states):
            out[link] = (tuple(s[4]), tuple(s[5]))
    return out


def _rgba8(rgba: Sequence[float]) -> list[int]:
    """A PyBullet colour (0..1 floats) as 8-bit RGBA."""
    return [int(round(255 * max(0.0, min(1.0, float(c))))) for c in rgba]
