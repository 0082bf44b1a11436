"""docs/extending.md, "A perception model": a detector registered in DETECTORS (here one that
drops what the default finds below the table top) is picked by name by `perceive_frame` and passes
the detectors registry's own test, unchanged; a grounding network kind in GROUNDERS likewise."""

from __future__ import annotations

from spg.perception.models import DEFAULT_GROUNDER, DETECTORS, GROUNDERS, GroundingModel, lattice_votes
from tests.perception import test_registry_detectors as detectors_test
from tests.perception import test_registry_grounders as grounders_test


def above_table(depth, camera, edge, config):
    """The default detector's blocks whose centre lies above the table top."""
    return tuple(d for d in lattice_votes(depth, camera, edge, config) if d.position[2] > 0)


def test_a_registered_detector_and_grounder_run_the_registry_tests(monkeypatch, tiny_grounder, tmp_path):
    monkeypatch.setitem(DETECTORS._items, "above-table", above_table)
    detectors_test.test_every_detector_finds_the_blocks("above-table", tiny_grounder)
    cnn = GROUNDERS.get(DEFAULT_GROUNDER)
    monkeypatch.setitem(GROUNDERS._items, "cnn-again", GroundingModel("the CNN, again", cnn.load, cnn.ensure))
    grounders_test.test_every_grounder_loads_and_grounds("cnn-again", tiny_grounder, tmp_path)
