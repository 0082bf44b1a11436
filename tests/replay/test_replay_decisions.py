"""The replay recorder's decisions, without the rerun SDK: what it logs, and when.

The recorder is given a stand-in for rerun (it records the calls) and a real PyBullet scene:
a pose is logged again only when it moved more than the tolerance since it was last LOGGED
(small creeps add up); after every reset the recording is cleared and every block logged anew,
however many resets there are; `every` skips calls but never the first one after a reset.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from spg.core.types import BlockSpec
from spg.replay.recorder import ReplayRecorder
from spg.world.tabletop import TabletopEnv


class FakeStream:
    def __init__(self) -> None:
        self.logged: list[tuple[str, str]] = []

    def log(self, entity: str, what: tuple[str, object], static: bool = False) -> None:
        self.logged.append((entity, what[0]))

    def set_time(self, *_a: object, **_k: object) -> None:
        pass


FAKE_RERUN = SimpleNamespace(
    Transform3D=lambda **kw: ("Transform3D", kw),
    Clear=lambda recursive: ("Clear", recursive),
    Boxes3D=lambda **kw: ("Boxes3D", kw),
    Asset3D=lambda **kw: ("Asset3D", kw),
)


def recorder(every: int = 1, tolerance: float = 1e-4) -> tuple[ReplayRecorder, FakeStream]:
    rec = ReplayRecorder.__new__(ReplayRecorder)  # no rerun: its stream is FakeStream
    stream = FakeStream()
    rec.path, rec.every, rec.tolerance = Path("x.rrd"), every, tolerance
    rec._rr, rec._rec = FAKE_RERUN, stream  # type: ignore[assignment]
    rec._reset_seen, rec._last, rec._calls, rec.steps_logged = -1, {}, 0, 0
    return rec, stream


IDENTITY = (0.0, 0.0, 0.0, 1.0)


def test_a_pose_is_logged_again_only_past_the_tolerance_since_last_logged():
    rec, stream = recorder(tolerance=1e-3)
    moves = [
        ((0.0, 0.0, 0.0), IDENTITY),  # first: logged
        ((0.0006, 0.0, 0.0), IDENTITY),  # 0.6 mm from the logged pose: not
        ((0.0012, 0.0, 0.0), IDENTITY),  # 1.2 mm from the logged pose (0.6 from the last seen): logged
        ((0.0012, 0.0, -0.0009), IDENTITY),  # 0.9 mm: not
        ((0.0012, 0.0, 0.0), (0.0, 0.0, 0.0011, 1.0)),  # the rotation moved 1.1e-3: logged
        ((0.0012, 0.0, 0.0), (0.0, 0.0, 0.0011, 1.0)),  # nothing moved: not
    ]
    logged = []
    for pose in moves:
        before = len(stream.logged)
        rec._move("world/blocks/0", pose)
        logged.append(len(stream.logged) > before)
    assert logged == [True, False, True, False, True, False]
    rec._move("world/blocks/1", moves[0])  # each entity has its own last pose
    assert stream.logged[-1] == ("world/blocks/1", "Transform3D")


@pytest.fixture(scope="module")
def env():
    with TabletopEnv() as e:
        yield e


def blocks(n: int) -> list[BlockSpec]:
    return [BlockSpec(i, "red", "cube", (0.1 * i, 0.2, 0.025)) for i in range(n)]


def test_every_reset_clears_the_recording_and_logs_every_block_anew(env):
    rec, stream = recorder(every=1000)
    counts = []
    for n in (3, 2):  # two resets, a different scene each time
        env.reset(0, blocks(n))
        stream.logged.clear()
        rec(env)  # the first call after a reset is logged, whatever `every` says
        kinds = stream.logged
        assert kinds[:2] == [("world/blocks", "Clear"), ("world/bodies", "Clear")]
        boxes = [e for e, k in kinds if k == "Boxes3D" and e.startswith("world/blocks/")]
        moved = [e for e, k in kinds if k == "Transform3D" and e.startswith("world/blocks/")]
        assert boxes == moved == [f"world/blocks/{i}" for i in range(n)]
        counts.append(rec.steps_logged)
        stream.logged.clear()
        rec(env)  # no reset since: skipped (every=1000)
        assert stream.logged == []
    assert counts == [1, 2]


def test_between_resets_only_what_moved_is_logged_again(env):
    rec, stream = recorder(every=1)
    env.reset(0, blocks(2))
    rec(env)
    stream.logged.clear()
    rec(env)  # nothing moved
    assert [e for e, _k in stream.logged if e.startswith("world/blocks")] == []
    env.reset(0, blocks(2))  # the same scene again: still a new scene, everything logged anew
    rec(env)
    assert ("world/blocks", "Clear") in stream.logged
    assert [e for e, k in stream.logged if k == "Transform3D" and e.startswith("world/blocks/")] == [
        "world/blocks/0",
        "world/blocks/1",
    ]


def test_every_skips_calls_between_logs(env):
    rec, stream = recorder(every=3, tolerance=0.0)
    env.reset(0, blocks(1))
    logged = []
    for _ in range(7):
        before = rec.steps_logged
        rec(env)
        logged.append(rec.steps_logged > before)
    assert logged == [True, False, True, False, False, True, False]
