"""Perception, measured: detection on held-out renders (clean, camera noise, changed light), time per
keyframe, colour/shape accuracy with confusion matrices, and the new colour word (chocolate).

    PYTHONPATH=. python benchmarks/bench_perception.py [--scenes 500] [--neural-dir DIR] [--out DIR]
        [--parts detection,timing,grounding,tracking,dataset3,new_word]

The grounding network is read from DIR/grounding.pt (default $SPG_NEURAL_DIR or .spg/neural;
trained there when missing).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np
import torch

from spg.concepts import CURRICULUM, paper_concepts
from spg.core.types import BlockSpec
from spg.eval.results import EvalConfig
from spg.eval.scoring import run_task
from spg.eval.tasks import all_tasks
from spg.neural.planner_modules import default_dir
from spg.perception.crops import crops_of
from spg.perception.detect import detect_blocks
from spg.perception.grounding_data import render_crops
from spg.perception.grounding_train import accuracy_table, ensure_grounder
from spg.perception.measure import CONDITIONS, measure_detection
from spg.perception.new_word_eval import new_word_experiment
from spg.perception.scenes import SceneRecipe, random_scene
from spg.perception.selector import GroundedSelector
from spg.perception.shape_evidence import shape_evidence
from spg.perception.tracking_eval import tracking_accuracy, write_episodes
from spg.robot.registry import make_robot
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv


def _print_confusion(table: dict, key: str = "confusion") -> None:
    cols = table["columns"]
    print("      truth \\ predicted " + " ".join(f"{c[:6]:>6s}" for c in cols))
    for name, row in zip(table["rows"], table[key]):
        print(f"      {name:>20s} " + " ".join(f"{v:6d}" for v in row))


def _timing(grounder, n: int = 40) -> dict[str, float]:
    """ms per keyframe of 18-22 blocks: detection alone, and detection + crops + grounding."""
    config = WorldConfig()
    recipe = SceneRecipe(min_blocks=18, max_blocks=22)
    frames = []
    with TabletopEnv(config) as env:
        for seed in range(n):
            env.reset(seed, random_scene(np.random.default_rng([seed, 99]), config, recipe))
            rgb, depth, _ = env.render()
            frames.append((rgb, depth))
    t0, c0 = time.perf_counter(), time.process_time()
    for _rgb, depth in frames:
        detect_blocks(depth, config.camera, config.edge)
    t1, c1 = time.perf_counter(), time.process_time()
    for rgb, depth in frames:
        dets = detect_blocks(depth, config.camera, config.edge)
        with torch.no_grad():
            grounder(torch.from_numpy(crops_of(rgb, depth, config.camera, config.edge, dets)))
    t2, c2 = time.perf_counter(), time.process_time()
    return {
        "detect_ms": 1000 * (t1 - t0) / n,
        "detect_and_ground_ms": 1000 * (t2 - t1) / n,
        "detect_cpu_ms": 1000 * (c1 - c0) / n,
        "detect_and_ground_cpu_ms": 1000 * (c2 - c1) / n,
    }


def _covered_lego_difference() -> int:
    """Pixels (RGB or depth) that differ between a covered lego brick and a covered cube."""
    config = WorldConfig()
    with TabletopEnv(config) as env:
        env.reset(
            0,
            (
                BlockSpec(0, "red", "lego", (0.1, 0.0, config.edge / 2)),
                BlockSpec(1, "green", "cube", (0.1, 0.0, 1.5 * config.edge)),
            ),
        )
        return shape_evidence(env, [0], ("cube",))[0]["cube"]


def _dataset_iii_through_perception(grounder) -> dict[str, float]:
    """Dataset III with the paper's own programs, their filter grounded on the rendered scene.

    The learned and the gold program are then the same: every IoU below 1 is perception's
    (a block misread, or missed). `spg eval --perception` measures the learned library.
    """
    config = EvalConfig(physics=True, perception=True)
    gold = paper_concepts()
    out: dict[str, list[float]] = {"simple": [], "complex": []}
    with TabletopEnv(config.world, placer=make_robot(config.robot).placer) as env:
        for task in all_tasks(("III",), None, 0, CURRICULUM):
            rec = run_task(task, gold, gold, config, env, None, lambda e: GroundedSelector(e, grounder))
            if rec.iou is not None:
                out[task.kind].append(rec.iou)
    return {f"iou_{k}": float(np.mean(v)) for k, v in out.items()} | {
        f"tasks_{k}": len(v) for k, v in out.items()
    }


PARTS = ("detection", "timing", "grounding", "tracking", "dataset3", "new_word")


def _tracking(grounder, out: Path, sizes: list[int]) -> dict[str, float]:
    """Shape and colour on the final keyframe of held-out curriculum demonstrations, with and without tracking."""
    paths = write_episodes(out / "tracking_episodes", CURRICULUM, sizes, seed=910_000)
    return asdict(tracking_accuracy(paths, grounder))


def main() -> None:
    """Run every measurement and print the numbers (and write them as JSON with --out)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=500, help="held-out detection scenes (clean)")
    ap.add_argument("--robust-scenes", type=int, default=100, help="scenes per robustness condition")
    ap.add_argument("--ground-scenes", type=int, default=100, help="held-out scenes for colour/shape")
    ap.add_argument("--neural-dir", type=Path, default=None)
    ap.add_argument("--parts", default=",".join(PARTS), help=f"comma-separated, of: {', '.join(PARTS)}")
    ap.add_argument("--tracking-sizes", default="3,5", help="sizes of the held-out tracking episodes")
    ap.add_argument("--out", type=Path, default=Path("benchmarks/out/perception"))
    args = ap.parse_args()
    parts = set(args.parts.split(","))
    if parts - set(PARTS):
        ap.error(f"--parts: unknown {', '.join(sorted(parts - set(PARTS)))} (known: {', '.join(PARTS)})")
    torch.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    results: dict = {}

    if "detection" in parts:
        print("== detection (geometry on the depth point cloud), held-out renders of 3-30 blocks ==")
    for name, n in (("clean", args.scenes), ("noise", args.robust_scenes), ("light", args.robust_scenes)):
        if "detection" not in parts:
            break
        t = time.perf_counter()
        s = measure_detection(range(100_000, 100_000 + n), CONDITIONS[name])
        results[f"detection_{name}"] = asdict(s)
        print(
            f"  {name:5s} {s.frames} frames, {s.blocks} blocks ({s.blocks - s.visible_blocks} with no visible pixel): "
            f"precision {s.precision:.4f}, recall over all blocks {s.recall:.4f}, over the {s.visible_blocks} "
            f"blocks with >= 1 visible pixel {s.recall_visible:.4f}; median 3-D error {s.median_error_mm:.2f} mm, "
            f"p95 {s.p95_error_mm:.2f} mm  [{time.perf_counter() - t:.0f} s]"
        )
        print(
            "        recall by visible pixels: "
            + ", ".join(f">={k}: {v:.4f}" for k, v in s.recall_by_visibility)
        )

    grounder = ensure_grounder(args.neural_dir or default_dir())
    if "timing" in parts:
        print("== time per keyframe (18-22 blocks, one thread) ==")
        timing = _timing(grounder)
        results["timing"] = timing
        print(
            f"  detection {timing['detect_ms']:.1f} ms, detection + grounding {timing['detect_and_ground_ms']:.1f} ms"
        )

    if "grounding" in parts:
        diff = _covered_lego_difference()
        results["covered_lego_vs_cube_differing_pixels"] = diff
        print(f"== a lego brick and a cube, each under a cube: {diff} RGB-D pixels differ ==")
        print("== colour and shape accuracy (grounding CNN on crops of detected blocks) ==")
    for name in ("clean", "noise", "light"):
        if "grounding" not in parts:
            break
        data = render_crops(
            range(200_000, 200_000 + args.ground_scenes), condition=CONDITIONS[name], with_evidence=True
        )
        table = accuracy_table(grounder, data)
        results[f"grounding_{name}"] = table
        sh, co = table["shape"], table["color"]
        print(
            f"  {name:5s} {table['n']} crops read (detections showing >= 1 own pixel), {co['unread']} matched "
            f"detections reading nothing ({co['unread_visible']} of them blocks with >= 1 visible pixel): colour "
            f"over the crops read {co['accuracy']:.4f}, over the blocks with >= 1 visible pixel (unread = wrong) "
            f"{co['accuracy_visible']:.4f}, over every matched block {co['accuracy_all']:.4f}"
        )
        print(
            f"        shape {sh['accuracy']:.4f}; over the {sh['shows']} blocks whose shape shows (drawn as "
            f"any other shape, >= 1 pixel changes) {sh['accuracy_shows']:.4f}; over the {sh['uncovered']} "
            f"uncovered {sh['accuracy_uncovered']:.4f}; over the {sh['determinable']} that are not a covered "
            f"cube / lego {sh['accuracy_determinable']:.4f}"
        )
        print(
            "        shape by pixels that show it: "
            + ", ".join(f">={k}: {a:.4f} ({n} crops)" for k, a, n in sh["accuracy_by_evidence"])
        )
        for key in ("color", "shape"):
            print(
                f"        {key} by visible pixels: "
                + ", ".join(f">={t}: {a:.4f} ({n} crops)" for t, a, n in table[key]["accuracy_by_visibility"])
            )
        if name == "clean":
            _print_confusion(table["color"])
            _print_confusion(table["shape"])
            print("      shape, over the blocks whose shape shows:")
            _print_confusion(table["shape"], "confusion_shows")

    if "tracking" in parts:
        print("== tracking through a demonstration's keyframes: the final keyframe read alone vs tracked ==")
        t = time.perf_counter()
        tr = _tracking(grounder, args.out, [int(v) for v in args.tracking_sizes.split(",")])
        results["tracking"] = tr
        print(
            f"  {tr['demos']} held-out demonstrations (15 curriculum concepts, distractors), {tr['matched']} of "
            f"{tr['blocks']} final-keyframe blocks matched ({tr['covered']} covered): colour {tr['color_frame']:.4f} "
            f"alone -> {tr['color_tracked']:.4f} tracked; shape {tr['shape_frame']:.4f} -> {tr['shape_tracked']:.4f}; "
            f"shape of the covered blocks {tr['shape_frame_covered']:.4f} -> {tr['shape_tracked_covered']:.4f}  "
            f"[{time.perf_counter() - t:.0f} s]"
        )
    if "dataset3" in parts:
        print(
            "== Dataset III (sizes 6-10), the paper's programs with filter grounded on the rendered scene =="
        )
        t = time.perf_counter()
        d3 = _dataset_iii_through_perception(grounder)
        results["dataset_iii_gold_programs"] = d3
        print(
            f"  IoU simple {d3['iou_simple']:.3f} ({d3['tasks_simple']} tasks), complex {d3['iou_complex']:.3f} "
            f"({d3['tasks_complex']} tasks)  [{time.perf_counter() - t:.0f} s]"
        )
    if "new_word" in parts:
        print("== a new colour word: chocolate from 3 demonstrations, everything else frozen ==")
        _model, rep = new_word_experiment(grounder, args.out / "chocolate", test_scenes=60)
        results["new_word"] = asdict(rep)
        print(
            f"  selection accuracy {rep.selection_accuracy:.4f} on {rep.test_crops} crops; colour accuracy of the "
            f"known colours {rep.color_accuracy_before:.4f} -> {rep.color_accuracy_after:.4f} "
            f"(forgetting {rep.forgetting_points:.2f} points); figure {rep.figure}"
        )
    (args.out / "results.json").write_text(json.dumps(results, indent=1))
    print(f"results: {args.out / 'results.json'}")


if __name__ == "__main__":
    main()
