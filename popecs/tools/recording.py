"""Input recordings made with the tools on say so in their header, so ``--replay`` turns the tools on too."""
from __future__ import annotations

import json
from typing import Any

from popecs.input.recording import Recorder

#: the header key that marks a recording made with the tools on
HEADER_KEY = "tools"


class ToolsRecorder(Recorder):
    """A :class:`~popecs.input.recording.Recorder` whose file header carries ``"tools": true``.

    The runs line (and so its checksum) is the plain recorder's; a replay
    that finds the mark adds the tools before playing (see
    :func:`recorded_with_tools`), so the recording replays to the same digest.
    """

    def dumps(self) -> str:
        """The recording as file text, its header marked."""
        header, _, rest = super().dumps().partition("\n")
        data = json.loads(header)
        data[HEADER_KEY] = True
        return json.dumps(data, separators=(",", ":"), sort_keys=True) + "\n" + rest


def recorded_with_tools(replay: Any) -> bool:
    """Whether a loaded :class:`~popecs.input.recording.ReplaySource` was recorded with the tools on."""
    header = getattr(replay, "header", None)
    return isinstance(header, dict) and header.get(HEADER_KEY) is True
