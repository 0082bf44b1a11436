"""What places the blocks and what records the build: `--robot`, `--video`, `--replay`.

Shared by `spg execute` and `spg do`: the options (one help text each) and the recorders they start.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from spg.robot.registry import DEFAULT_ROBOT, ROBOTS, Robot, make_robot

if TYPE_CHECKING:  # the recorders are imported when a run asks for them
    from spg.replay.recorder import ReplayRecorder
    from spg.robot.video import VideoRecorder


def robot_option() -> Any:
    """`--robot NAME`, its choices read from the robot registry."""
    return typer.Option(
        DEFAULT_ROBOT,
        "--robot",
        help=f"What places the blocks: {', '.join(ROBOTS)} (teleport: fast; panda: a Franka arm picks "
        "and places; random scenes within its reach).",
    )


def video_option() -> Any:
    """`--video FILE.gif|FILE.mp4`."""
    return typer.Option(None, "--video", help="Render the build from the camera: FILE.gif or FILE.mp4.")


def replay_option() -> Any:
    """`--replay FILE.rrd`."""
    return typer.Option(
        None,
        "--replay",
        help="A 3-D replay to rotate in the rerun viewer: FILE.rrd (needs the extra: pip install 'spg\\[replay]').",
    )


@dataclass(frozen=True)
class BuildOutputs:
    """The robot of a run and the recorders hooked into it (None where not asked for)."""

    robot: Robot
    video: Path | None
    recorder: VideoRecorder | None
    replayer: ReplayRecorder | None

    @classmethod
    def start(cls, robot: str, video: Path | None, replay: Path | None) -> BuildOutputs:
        """Check the file names (bad ones are exit 2 before anything moves), then build the robot."""
        from spg.replay.recorder import ReplayRecorder
        from spg.robot.video import VideoRecorder, check_video_path

        recorder = VideoRecorder() if video is not None and check_video_path(video) else None
        replayer = ReplayRecorder(replay) if replay is not None else None
        return cls(make_robot(robot, on_frame=recorder, on_step=replayer), video, recorder, replayer)

    def finish(self) -> None:
        """Write what was recorded: the video's frames, the replay's steps (each file atomically)."""
        if self.recorder is not None and self.video is not None and self.recorder.frames:
            self.recorder.write(self.video)
        if self.replayer is not None and self.replayer.steps_logged:
            self.replayer.close()
