"""The perception section of the `spg demo` report: the closed loop first (the agent acting on what it
sees), then detection, colour/shape accuracy, a new colour.

Small samples so the section costs seconds; the full measurements are in
benchmarks/bench_perception.py. The grounding network is the pre-trained one
(grounding.pt beside the neural checkpoints) when present, else a small one trained here.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable

from spg.neural.planner_modules import default_dir
from spg.perception.grounding_data import render_crops
from spg.perception.grounding_net import Grounder
from spg.perception.grounding_train import (
    CHECKPOINT_FILE,
    GroundingTrainConfig,
    accuracy_table,
    load_grounder,
    train_grounding,
)
from spg.perception.measure import CONDITIONS, measure_detection
from spg.perception.new_word import NewWordConfig
from spg.perception.new_word_eval import new_word_experiment
from spg.perception.stored_measurements import eval_lines, loop_lines
from spg.perception.tracking_eval import tracking_accuracy, write_episodes
from spg.pipeline.report import ExtraSection


@dataclass(frozen=True)
class PerceptionSectionConfig:
    """Sample sizes of the report section (the benchmark uses hundreds)."""

    detection_scenes: int = 10
    grounding_scenes: int = 10
    small_model: GroundingTrainConfig = GroundingTrainConfig(scenes=30, epochs=30, batch=32)
    new_word_test_scenes: int = 8
    new_word: NewWordConfig = NewWordConfig(iterations=80)
    tracking_concepts: tuple[str, ...] = ("tower", "column", "staircase", "pyramid")
    tracking_sizes: tuple[int, ...] = (3,)
    neural_dir: Path | None = None
    closed_loop: bool = True
    nudge_seeds: tuple[int, ...] = (0,)


def _confusion_text(table: dict[str, Any], key: str = "confusion") -> str:
    """A confusion matrix as fixed-width text (rows: truth, columns: predicted)."""
    cols = table["columns"]
    lines = ["truth \\ predicted".rjust(18) + " " + " ".join(f"{c[:7]:>7s}" for c in cols)]
    for name, row in zip(table["rows"], table[key]):
        lines.append(f"{name:>18s} " + " ".join(f"{v:7d}" for v in row))
    return "\n".join(lines)


def _grounder(config: PerceptionSectionConfig, log: Callable[[str], None]) -> tuple[Grounder, str]:
    """The pre-trained grounding network, or a small one trained now (and which it is)."""
    path = (config.neural_dir or default_dir()) / CHECKPOINT_FILE
    if path.is_file():
        return load_grounder(path), f"pre-trained ({path})"
    log("perception: no pre-trained grounding network; training a small one for the report")
    model, rep = train_grounding(config.small_model)
    return (
        model,
        f"small, trained for this report on {rep.crops} crops in {rep.seconds:.0f} s "
        "(`spg pretrain` trains the full one)",
    )


def _closed_loop(
    grounder: Grounder, out: Path, config: PerceptionSectionConfig, log: Callable[[str], None]
) -> tuple[list[str], tuple[tuple[str, Path], ...], dict[str, Any]]:
    """The closed loop first: the paper's instructions and goal scenes by sight, a knocked block put back."""
    if not config.closed_loop:
        return [], (), {}
    from spg.concepts import paper_concepts
    from spg.pipeline.closed_loop import nudge_experiment, paper_runs

    log("perception: the closed loop (the paper's instructions and goal scenes, acting by sight)")
    concepts = paper_concepts()
    runs = paper_runs(concepts, grounder, neural_dir=config.neural_dir)
    nudge = nudge_experiment(concepts, grounder, out, config.nudge_seeds, log=log)
    lines = [
        "Closed loop (`--perception`): the agent's blocks are its detections (own ids, centres from depth, "
        "words from pixels); every move carries what a physics query finds at a perceived centre; after "
        "every placement it looks again. Checks on the simulator's final scene / on the last image:",
        *(
            f"  {r.name}: {'ok' if r.ok else 'FAILED'}, checks {r.checks_true}/{r.checks} / {r.checks_seen}/"
            f"{r.checks}, {r.moves} moves" + (f" ({r.error[:100]})" if r.error else "")
            for r in runs
        ),
        f"A block knocked off mid-build ({nudge.runs} tower(s) of 4): noticed {nudge.noticed}, put back "
        f"{nudge.repaired}, every check held {nudge.ok}.",
        "",
    ]
    images = (
        (("knocked off, seen on the next image, put back", Path(nudge.figure)),)
        if Path(nudge.figure).is_file()
        else ()
    )
    return lines, images, {"runs": [r.to_json() for r in runs], "nudge": nudge.to_json()}


def perception_section(
    run_dir: Path, log: Callable[[str], None], config: PerceptionSectionConfig = PerceptionSectionConfig()
) -> ExtraSection | None:
    """Detection and grounding numbers on held-out renders, their confusion matrices, the chocolate figure."""
    t0 = time.perf_counter()
    log("perception: detection and grounding on held-out renders")
    det = measure_detection(range(300_000, 300_000 + config.detection_scenes), CONDITIONS["clean"])
    grounder, which = _grounder(config, log)
    data = render_crops(range(310_000, 310_000 + config.grounding_scenes), with_evidence=True)
    acc = accuracy_table(grounder, data)
    out = run_dir / "perception"
    out.mkdir(parents=True, exist_ok=True)
    log("perception: colour and shape through demonstrations' keyframes (tracking)")
    episodes = write_episodes(
        out / "tracking_episodes", config.tracking_concepts, config.tracking_sizes, 920_000
    )
    track = tracking_accuracy(episodes, grounder)
    log("perception: learning the colour word 'chocolate' from 3 demonstrations")
    _m, word = new_word_experiment(
        grounder, out, test_scenes=config.new_word_test_scenes, config=config.new_word
    )
    loop_run_lines, loop_images, loop_data = _closed_loop(grounder, out, config, log)
    text = "\n".join(
        [
            *eval_lines(),
            *loop_lines(),
            *loop_run_lines,
            f"Detection (geometry on the depth point cloud), {det.frames} held-out scenes of 3-30 blocks, "
            f"{det.blocks} blocks: precision {det.precision:.3f}; recall over all blocks {det.recall:.3f}, "
            f"over the {det.visible_blocks} blocks with at least one visible pixel {det.recall_visible:.3f} "
            f"({det.blocks - det.visible_blocks} blocks show no pixel; those found were inferred under a block "
            f"standing on them); median 3-D error {det.median_error_mm:.2f} mm, "
            f"{det.ms_per_frame:.0f} ms per keyframe.",
            f"Grounding network: {which}. On {acc['n']} crops of detected blocks showing a pixel of their own: "
            f"colour accuracy {acc['color']['accuracy']:.3f} ({acc['color']['accuracy_visible']:.3f} over the blocks "
            f"with a visible pixel, counting the {acc['color']['unread_visible']} a detection read nothing of as "
            f"wrong; {acc['color']['accuracy_all']:.3f} over every matched block, the {acc['color']['unread']} known "
            f"only from geometry included), shape accuracy {acc['shape']['accuracy']:.3f}; shape accuracy "
            f"{acc['shape']['accuracy_shows']:.3f} over the {acc['shape']['shows']} blocks whose shape shows: "
            "drawn as any other shape, at least one pixel of the image changes (a lego brick under another "
            "block renders exactly like a cube, its studs hidden inside the block above; so does a die whose "
            "visible sliver carries no pip).",
            f"Tracking through a demonstration's keyframes ({track.demos} held-out demonstrations of "
            f"{', '.join(config.tracking_concepts)} among distractors; {track.matched} blocks on their final "
            f"keyframes, {track.covered} of them covered): shape read on the final keyframe alone "
            f"{track.shape_frame:.3f}, tracked {track.shape_tracked:.3f} (covered blocks "
            f"{track.shape_frame_covered:.3f} -> {track.shape_tracked_covered:.3f}: a brick seen before a "
            "block was put on it stays a brick); "
            f"colour {track.color_frame:.3f} -> {track.color_tracked:.3f}.",
            f"New colour '{word.word}' from {word.demos} images-only tower demonstrations, everything else "
            f"frozen: selection accuracy {word.selection_accuracy:.3f} on {word.test_crops} crops; colour accuracy "
            f"of the known colours {word.color_accuracy_before:.3f} -> {word.color_accuracy_after:.3f} "
            f"(forgetting {word.forgetting_points:.2f} points).",
            "",
            "Colour confusion (rows: truth, columns: predicted):",
            _confusion_text(acc["color"]),
            "",
            "Shape confusion, every crop read:",
            _confusion_text(acc["shape"]),
            "",
            "Shape confusion, the blocks whose shape shows:",
            _confusion_text(acc["shape"], "confusion_shows"),
            "",
            f"(small samples, {time.perf_counter() - t0:.0f} s; full numbers: benchmarks/bench_perception.py)",
        ]
    )
    return ExtraSection(
        title="Perception: the closed loop, detection, visual grounding, a new colour",
        text=text,
        preformatted=True,
        images=(
            *loop_images,
            (
                f"probability of selecting '{word.word}' blocks rising while magenta stays put",
                Path(word.figure),
            ),
        ),
        data={
            "closed_loop": loop_data,
            "detection": asdict(det),
            "grounding": acc,
            "tracking": asdict(track),
            "new_word": asdict(word),
        },
    )
