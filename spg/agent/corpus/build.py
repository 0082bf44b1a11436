"""Write the corpus files (dev.jsonl, heldout.jsonl, refuse.jsonl) from the entry lists.

python -m spg.agent.corpus.build [--part heldout]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Callable

from spg.agent.corpus.entries import Json
from spg.core.files import write_text_atomic


def _makers() -> dict[str, Callable[[], list[Json]]]:
    from spg.agent.corpus.heldout1 import heldout_entries
    from spg.agent.corpus.heldout2 import heldout2_entries
    from spg.agent.corpus.heldout3 import heldout3_entries
    from spg.agent.corpus.heldout4 import heldout4_entries
    from spg.agent.corpus.heldout5 import heldout5_entries
    from spg.agent.corpus.heldout6 import heldout6_entries
    from spg.agent.corpus.refuse import refuse_entries

    makers: dict[str, Callable[[], list[Json]]] = {
        "heldout1": heldout_entries,
        "heldout2": heldout2_entries,
        "heldout3": heldout3_entries,
        "heldout4": heldout4_entries,
        "heldout5": heldout5_entries,
        "heldout6": heldout6_entries,
        "refuse": refuse_entries,
    }
    try:
        from spg.agent.corpus.dev import dev_entries
    except ImportError:
        return makers
    makers["dev"] = dev_entries
    return makers


def main() -> None:
    """Write the parts asked for (all by default)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", action="append", default=[])
    args = ap.parse_args()
    here = Path(__file__).parent
    makers = _makers()
    for part in args.part or list(makers):
        entries = makers[part]()
        texts = [str(e["text"]) for e in entries]
        if len(set(texts)) != len(texts):
            raise SystemExit(f"{part}: duplicate instructions")
        write_text_atomic(here / f"{part}.jsonl", "".join(json.dumps(e) + "\n" for e in entries))
        print(f"{part}: {len(entries)} entries")


if __name__ == "__main__":
    main()
