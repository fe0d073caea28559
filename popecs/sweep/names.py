"""Names the parts of a sweep share (kept apart so the command line can load without the engine)."""
from __future__ import annotations

#: the column of a row that holds its seed (the setting's keys come before it, the summary after)
SEED = "seed"
#: ``--ray`` with no address: start a local Ray cluster for the sweep (any other value is an address to join)
LOCAL_RAY = "local"
