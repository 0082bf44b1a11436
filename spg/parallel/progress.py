"""A progress bar for a long map over tasks (a cluster's evaluation): done / total, elapsed, ETA.

On stderr (stdout stays clean for --json), with rich: when stderr is a terminal the bar is
redrawn live; otherwise (a log file, a cluster job's output) rich prints it once at the end.
"""

from __future__ import annotations

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskProgressColumn,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)


def task_progress(label: str) -> Progress:
    """A rich Progress labelled `label`: description, bar, percent, done/total, elapsed, ETA."""
    return Progress(
        # markup off: a description (or label) with brackets prints as it is
        TextColumn(label.replace("{", "{{").replace("}", "}}"), style="bold", markup=False),
        TextColumn("{task.description}", markup=False),
        BarColumn(),
        TaskProgressColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=False,
    )
