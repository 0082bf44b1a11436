"""`ray start` for a worker node on a loopback-only cluster: `python -m tests.parallel.ray_node start …`.

Ray's CLI, unchanged but for one thing: Ray replaces a loopback address ("127.0.0.1",
"localhost") in `--address` and `--node-ip-address` by the machine's routable address, so a
worker node would look for the head, and bind its own servers, beyond the loopback interface.
Here that replacement is the identity; everything else is Ray's own `ray start`.
"""

from __future__ import annotations

import sys

from ray._private import services
from ray.scripts.scripts import main


def _as_given(host: str) -> str:
    """The address unchanged (Ray's resolve_ip_for_localhost, for a cluster on one machine)."""
    return host


if __name__ == "__main__":
    services.resolve_ip_for_localhost = _as_given
    sys.exit(main())
