"""Instructions of every family solved with Z3 and executed on the lattice; the final scene is checked."""

import dataclasses

import pytest

from spg.agent.agent import Surroundings, do_instruction
from spg.agent.checker import check_scene, observe_cells
from spg.agent.slots import concept_slots
from spg.core.errors import CannotBeDoneError, UnknownConceptError
from spg.core.types import Pose, Scene
from spg.world.config import WorldConfig
from tests.agent.conftest import PAPER_EXAMPLES, loose_blocks, stack

INSTRUCTIONS = [
    # 1. neighbour relations
    "build a row of size 4 such that all blocks have the same color as the block to their left",
    "build a tower of size 4 such that no block has the same colour as the block on top of it",
    "build a pyramid of height 3 such that every block on top of a red block is blue",
    "build a staircase of size 3 so that each block has a different shape from the block to its right",
    "build a column of size 4 such that all blocks have the same color as the block in front of them",
    "build a tower of size 3 such that all blocks have the same shape as the block below them",
    "make a pyramid of height 3 where no two neighbouring blocks have the same color",
    # 2. near
    "build a row of size 5. no green block is next to a blue or yellow block. at least 2 blocks are green",
    "build a pyramid of size 2 such that no red block is adjacent to a red block",
    # 3. alternation
    "build a row of size 6 using alternating blue and red blocks",
    "build a tower of size 5 with alternating colors",
    "build a staircase of size 3 using alternating cubes and dice",
    "build a row of size 6 with blocks alternating between red, green and blue",
    # 4. counts
    "build a row of size 5 where exactly 2 blocks are blue and the rest red",
    "build a tower of size 4 using only lego",
    "build a row of size 4 with no dice",
    "build a boundary of size 3 such that at least 3 blocks are yellow and at most 2 blocks are cubes",
    "build an x of size 2 such that exactly one block is a white cube",
    # 5. totals
    "build a staircase of total 6 blocks",
    "build a pyramid with a total of 9 blocks, no block has the same color as the block to its left",
    # 6. sizes from the scene
    "build a row as long as the existing row of red cubes using green blocks",
    "build a tower of blue lego as tall as the existing tower of yellow lego",
    "build a staircase of magenta dice with the same size as the existing staircase of orange cubes",
    "build a row of size 4 such that no block has the same shape as the block to its left",
    "build a tower of size 3 such that every block below a green block is yellow",
    "build a row of size 5 such that no blue block touches a red block and exactly 2 blocks are red",
    "build a column of size 3 using alternating green and white dice",
    "build a pyramid of total 4 blocks using only red lego",
    # combinations
    "build a staircase of size 4 such that all blocks have the same color as the block to their left, "
    "no block has the same color as the block on top of it and no dice",
]


@pytest.mark.parametrize("text", PAPER_EXAMPLES + tuple(INSTRUCTIONS))
def test_instruction_is_built_and_every_constraint_holds(text, concepts):
    out = do_instruction(text, concepts, seed=3, executor="lattice")
    assert out.ok, out.error
    assert len(out.checks) == 1 + len(out.reading.constraints)
    assert all(c.satisfied for c in out.checks), out.checks
    # the structure, looked up again here: every cell holds a moved block of the filter
    goal = out.grounding.goal
    cells = [s.cell for s in concept_slots(concepts, goal.concept, goal.sizes, goal.edge)]
    seen = observe_cells(out.execution.final, cells, goal.start, goal.edge)
    assert len(seen) == len(cells) == len(out.execution.moves)
    kind = out.reading.filter_kind
    assert all(kind.matches(o.color, o.shape) for o in seen.values())


def test_lambda1_rows_share_a_colour_and_neighbouring_rows_differ(concepts):
    out = do_instruction(PAPER_EXAMPLES[0], concepts, seed=0, executor="lattice")
    goal = out.grounding.goal
    cells = [s.cell for s in concept_slots(concepts, "staircase", (5,), goal.edge)]
    seen = observe_cells(out.execution.final, cells, goal.start, goal.edge)
    rows = [{o.color for c, o in seen.items() if c[2] == z} for z in range(5)]
    assert all(len(r) == 1 for r in rows)
    assert all(rows[z] != rows[z + 1] for z in range(4))


def test_lambda3_alternates_in_the_tower(concepts):
    out = do_instruction(PAPER_EXAMPLES[2], concepts, seed=5, executor="lattice")
    colours = [s.color for s in out.grounding.goal.slots]
    assert len(colours) == 6 and set(colours) == {"blue", "red"}
    assert all(a != b for a, b in zip(colours, colours[1:]))


def test_find_size_reads_the_existing_tower(concepts):
    world = WorldConfig()
    blocks = stack(("white", "dice"), 4, 0.3, 0.2, 0) + loose_blocks([("green", "dice")] * 6, 10)
    out = do_instruction(PAPER_EXAMPLES[1], concepts, Surroundings(tuple(blocks), world), executor="lattice")
    assert out.grounding.sizes == (4,) and out.ok
    assert out.grounding.references[0].block_ids == (0, 1, 2, 3)
    # the white tower was not touched
    moved = {m.object_id for m in out.execution.moves}
    assert moved.isdisjoint({0, 1, 2, 3})


def test_find_size_of_a_row_takes_the_longest_anchor(concepts):
    blocks = stack(("red", "cube"), 3, -0.2, 0.3, 0, step=(1, 0, 0)) + loose_blocks(
        [("green", "lego")] * 5, 10
    )
    out = do_instruction(
        "build a row as long as the row of red cubes using green blocks",
        concepts,
        Surroundings(tuple(blocks), WorldConfig()),
        executor="lattice",
    )
    assert out.grounding.sizes == (3,) and out.ok


def test_unsatisfiable_names_the_conflicting_constraints_only(concepts):
    blocks = loose_blocks([("red", "cube")] * 5 + [("blue", "cube")] * 5)
    text = (
        "build a tower of size 3 such that exactly 2 blocks are blue and no dice. "
        "every block is red. at most 3 blocks are lego"
    )
    with pytest.raises(CannotBeDoneError, match="unsatisfiable") as err:
        do_instruction(text, concepts, Surroundings(tuple(blocks), WorldConfig()), executor="lattice")
    msg = str(err.value)
    assert '"exactly two blocks are blue"' in msg and '"every block is a red block"' in msg
    assert "no block is a die" not in msg and "lego" not in msg


def test_staircase_colour_rows_need_two_colours(concepts):
    blocks = loose_blocks([("red", "cube")] * 20)
    with pytest.raises(CannotBeDoneError, match="no block has the same color"):
        do_instruction(
            PAPER_EXAMPLES[0], concepts, Surroundings(tuple(blocks), WorldConfig()), executor="lattice"
        )


def test_not_enough_blocks_says_needed_and_available(concepts):
    blocks = loose_blocks([("red", "cube")] * 3 + [("blue", "cube")] * 6)
    with pytest.raises(CannotBeDoneError, match=r"needs 6 red blocks, the scene has 3"):
        do_instruction(
            "build a tower of size 6 using only red blocks",
            concepts,
            Surroundings(tuple(blocks), WorldConfig()),
            executor="lattice",
        )
    with pytest.raises(CannotBeDoneError, match=r"needs 10 blocks, the scene has 9"):
        do_instruction(
            "build a staircase of size 4",
            concepts,
            Surroundings(tuple(blocks), WorldConfig()),
            executor="lattice",
        )


def test_sizes_that_disagree_and_missing_references(concepts):
    blocks = tuple(loose_blocks([("red", "cube")] * 12))
    with pytest.raises(CannotBeDoneError, match="the sizes disagree"):
        do_instruction(
            "build a staircase of size 3 of total 10 blocks", concepts, Surroundings(blocks, WorldConfig())
        )
    with pytest.raises(CannotBeDoneError, match="no staircase has exactly 7 blocks"):
        do_instruction("build a staircase of total 7 blocks", concepts, Surroundings(blocks, WorldConfig()))
    with pytest.raises(CannotBeDoneError, match="no existing tower of white dice"):
        do_instruction(PAPER_EXAMPLES[1], concepts, Surroundings(blocks, WorldConfig()))


def test_unknown_concept_says_how_to_teach_it(concepts):
    with pytest.raises(
        UnknownConceptError, match=r"unknown concept 'rewot'.*spg demos generate --concept rewot"
    ):
        do_instruction("build a rewot of size 3", concepts)


def test_at_anchors_the_head_and_refuses_taken_cells(concepts):
    world = WorldConfig()
    blocks = tuple(loose_blocks([("red", "cube")] * 4))
    out = do_instruction(
        "build a row of size 3", concepts, Surroundings(blocks, world), at=(0.1, 0.2), executor="lattice"
    )
    assert out.grounding.goal.start[:2] == (0.1, 0.2) and out.ok
    with pytest.raises(CannotBeDoneError, match="taken by block"):  # with physics, spg.goal clears them
        do_instruction(
            "build a row of size 3",
            concepts,
            Surroundings(blocks, world),
            at=(-0.8, -0.5),
            executor="lattice",
        )
    with pytest.raises(CannotBeDoneError, match="edge of the table"):
        do_instruction("build a row of size 3", concepts, Surroundings(blocks, world), at=(0.88, 0.0))


def test_checker_catches_a_scene_that_breaks_a_constraint(concepts):
    out = do_instruction(PAPER_EXAMPLES[2], concepts, seed=1, executor="lattice")
    goal = out.grounding.goal
    final = out.execution.final
    top, below = goal.slots[-1].object_id, goal.slots[-2].object_id
    pos = {o.id: o.pose.position for o in final.objects}
    swapped = Scene(
        tuple(
            dataclasses.replace(
                o, pose=Pose(pos[below] if o.id == top else pos[top] if o.id == below else pos[o.id])
            )
            for o in final.objects
        )
    )
    args = (
        concepts,
        "tower",
        (6,),
        goal.start,
        goal.edge,
        out.reading.filter_kind,
        out.reading.constraints,
        "t",
    )
    assert all(c.satisfied for c in check_scene(final, *args))
    broken = check_scene(swapped, *args)
    verdict = {c.constraint: c.satisfied for c in broken}
    assert verdict["the blocks alternate between blue and red blocks (in build order)"] is False
    assert verdict["the structure has six blocks in total"] is True
    # a block taken away: the structure check fails
    gone = Scene(tuple(o for o in final.objects if o.id != top))
    assert check_scene(gone, *args)[0].satisfied is False
