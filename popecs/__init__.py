"""popecs: an entity-component-system engine for Pop-style games (a Python port of Rudy Rucker's Pop framework).

Packages, one concern each: :mod:`popecs.ecs` (the World: esper entities
plus numpy columns, components, save files), :mod:`popecs.physics`,
:mod:`popecs.collisions`, :mod:`popecs.md2` (Quake II models),
:mod:`popecs.render` and :mod:`popecs.camera` (moderngl drawing),
:mod:`popecs.input` (controls and listeners), :mod:`popecs.loop` (the
fixed-step game loop, runners, the game command line) and
:mod:`popecs.config` (games as TOML world configurations).
"""

__version__ = "0.1.0"
