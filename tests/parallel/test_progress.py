"""The progress bar of a long map: its label and descriptions print whole (no rich markup)."""

from rich.progress import TextColumn

from spg.parallel.progress import task_progress

BRACKETS = "spg[ray] on [bold]not bold[/] {braces}"


def test_label_and_description_print_as_they_are():
    bar = task_progress("eval [x] {y}")
    bar.add_task(BRACKETS, total=2)
    (task,) = bar.tasks
    texts = [c.render(task).plain for c in bar.columns if isinstance(c, TextColumn)]
    assert texts[:2] == ["eval [x] {y}", BRACKETS]
    # what the label column did before: read as markup, "[x]" is gone
    assert TextColumn("[bold]eval [x][/] {task.description}").render(task).plain != f"eval [x] {BRACKETS}"
