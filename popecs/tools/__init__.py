"""Pop's cursor tools (``--tools``): pick, drag, pin, zap and replicate critters with the mouse.

A developer's aid: ``tools_plugin(game)`` adds a :class:`ToolSystem` that
reads the tool keys (1 to 5 by default, the actions ``tool_pick`` ...
``tool_replicate``), the left mouse button and the cursor's world position
from each step's input, so a session with tools is recorded and replayed
like any other input. :mod:`popecs.tools.panel` draws the active tool, the
selected body's components and rings round the selection and the pins.
"""
from popecs.tools.actions import TOOL_ACTIONS, TOOL_DOC, TOOL_KEYS, TOOLS, with_tool_actions
from popecs.tools.picking import pick_row
from popecs.tools.recording import ToolsRecorder, recorded_with_tools
from popecs.tools.system import RESOURCE, ToolSystem, fresh_state, tools_plugin, tools_state

__all__ = [
    "TOOLS", "TOOL_ACTIONS", "TOOL_DOC", "TOOL_KEYS", "RESOURCE", "ToolSystem", "ToolsRecorder", "fresh_state",
    "pick_row", "recorded_with_tools", "tools_plugin", "tools_state", "with_tool_actions",
]
