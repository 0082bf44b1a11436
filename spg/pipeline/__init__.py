"""The top floor: the `spg demo` job, its report and the report's sections.

Measurement (tasks, metrics, tables, results) is spg.eval's; this package schedules it, adds the
sections of the other capabilities (spg.pipeline.sections, listed once, in report order) and
writes runs/<time>/report.html. Nothing below it imports it.
"""
