"""`spg perceive`: the blocks perception finds in a keyframe, with boxes and attribute probabilities."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from spg.cli.app import app
from spg.cli.console import stderr_console, stdout_console
from spg.cli.options import UsageError


def _keyframe_files(target: Path, keyframe: int | None) -> tuple[Path, Path, Path | None]:
    """(rgb png, depth png, demo.json or None) named by a demonstration folder or an RGB png."""
    if target.is_dir():
        rgbs = sorted(target.glob("keyframe_*_rgb.png"))
        if not rgbs:
            raise UsageError(f"{target}: no keyframe_XX_rgb.png in this folder")
        if keyframe is None:
            rgb = rgbs[-1]
        else:
            rgb = target / f"keyframe_{keyframe:02d}_rgb.png"
            if not rgb.is_file():
                raise UsageError(f"--keyframe: {rgb} not found ({len(rgbs)} keyframes here)")
    elif target.is_file():
        if not target.name.endswith("_rgb.png"):
            raise UsageError(
                f"{target}: expected a keyframe RGB image named *_rgb.png or a demonstration folder"
            )
        rgb = target
    else:
        raise UsageError(f"{target}: no such file or folder")
    depth = rgb.with_name(rgb.name[: -len("_rgb.png")] + "_depth.png")
    if not depth.is_file():
        raise UsageError(f"{rgb}: its depth image {depth.name} is missing beside it")
    demo = rgb.parent / "demo.json"
    return rgb, depth, demo if demo.is_file() else None


@app.command("perceive")
def perceive(
    target: Path = typer.Argument(
        ..., help="A demonstration folder (its last keyframe) or a keyframe *_rgb.png."
    ),
    png: Path | None = typer.Option(None, "--png", help="Write the keyframe with boxes and labels here."),
    keyframe: int | None = typer.Option(
        None, "--keyframe", help="Which keyframe of the folder (default the last)."
    ),
    neural_dir: Path | None = typer.Option(
        None, "--neural-dir", help="Where grounding.pt is (default $SPG_NEURAL_DIR or .spg/neural)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Machine-readable result on stdout."),
) -> None:
    """Detect the blocks of a keyframe from its RGB-D images and the camera; ground colour and shape."""
    import numpy as np
    from PIL import Image

    from spg.demos.images_schema import load_images_demonstration, read_demonstration_file
    from spg.ground.demonstration import ImagesDemonstration
    from spg.perception.demos import perceive_frame
    from spg.perception.detect import DetectorConfig
    from spg.perception.draw import draw_perceived
    from spg.perception.loaders import grounder_from
    from spg.world.config import WorldConfig

    rgb_path, depth_path, demo_path = _keyframe_files(target, keyframe)
    world = WorldConfig()
    camera, edge, where = world.camera, world.edge, "the default camera"
    if demo_path is not None:
        demo = read_demonstration_file(demo_path)
        if isinstance(demo, ImagesDemonstration):
            demo = load_images_demonstration(demo_path)
            camera, where = demo.camera, f"the camera of {demo_path}"
        edge = demo.edge
    rgb = np.asarray(Image.open(rgb_path).convert("RGB"), dtype=np.uint8)
    depth = np.asarray(Image.open(depth_path), dtype=np.float32) / 1000.0
    if (rgb.shape[1], rgb.shape[0]) != (camera.width, camera.height) or depth.shape != rgb.shape[:2]:
        raise UsageError(
            f"{rgb_path}: image is {rgb.shape[1]}x{rgb.shape[0]} (depth {depth.shape[1]}x{depth.shape[0]}), "
            f"{where} is {camera.width}x{camera.height}"
        )
    grounder = grounder_from(neural_dir, stderr_console().print)()
    frame = perceive_frame(rgb, depth, camera, edge, grounder, DetectorConfig())
    colors, shapes = grounder.config.colors, grounder.config.shapes
    objects = []
    for i, d in enumerate(frame.detections):
        objects.append(
            {
                "box": [round(v, 5) for v in d.box.as_tuple()],
                "position": [round(v, 5) for v in d.position],
                "yaw": round(d.yaw, 4),
                "color": colors[int(np.argmax(frame.color_probs[i]))],
                "shape": shapes[int(np.argmax(frame.shape_probs[i]))],
                "colors": {c: round(float(p), 4) for c, p in zip(colors, frame.color_probs[i])},
                "shapes": {s: round(float(p), 4) for s, p in zip(shapes, frame.shape_probs[i])},
            }
        )
    if png is not None:
        draw_perceived(rgb, frame, grounder, png)
    if as_json:
        print(json.dumps({"keyframe": str(rgb_path), "camera": where, "objects": objects}))
        return
    out = stdout_console()
    out.print(f"{rgb_path}: {len(objects)} blocks ({where})")
    for i, d in enumerate(frame.detections):
        ci, si = int(np.argmax(frame.color_probs[i])), int(np.argmax(frame.shape_probs[i]))
        pc, ps = frame.color_probs[i, ci], frame.shape_probs[i, si]
        pos = ", ".join(f"{v:+.3f}" for v in d.position)
        box = ", ".join(f"{v:.3f}" for v in d.box.as_tuple())
        out.print(f"  {i:2d} {colors[ci]:>9s} {pc:.2f} {shapes[si]:>5s} {ps:.2f}  at ({pos}) m  box ({box})")
    if png is not None:
        out.print(f"picture: {png}")
