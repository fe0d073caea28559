"""The order of concerns in one fixed step (Pop's step), as System priorities (higher runs first).

input -> listeners -> forces -> integrate + edges -> collisions -> rules ->
deferred spawns/deletes -> animation -> camera. Drawing happens once per
rendered frame, outside the fixed step.
"""

INPUT = 1000
LISTENERS = 900
FORCES = 800
INTEGRATE = 700
COLLISIONS = 600
RULES = 500
LIFECYCLE = 400
ANIMATION = 300
CAMERA = 200
