"""A composite sprite's parts are plain data in a save and a state digest, and come back as parts."""
from popecs.ecs.components import component_from_dict, component_to_dict
from popecs.render.components import Sprite
from popecs.render.sprite_book import Part


def test_composite_parts_round_trip_through_plain_data():
    sprite = Sprite(kind="composite", parts=(Part("polygon", sides=3), Part("line", start=(0.1, 0.0), end=(1.4, 0.0),
                                                                            width=0.14, color=(0.8, 0.8, 0.9))))
    data = component_to_dict(sprite)
    assert data["parts"][0] == {"shape": "polygon", "offset": [0.0, 0.0], "scale": 1.0, "angle": 0.0, "sides": 3,
                                "width": 0.2, "start": [0.0, 0.0], "end": [1.0, 0.0], "color": None}
    import json
    back = component_from_dict("Sprite", json.loads(json.dumps(data)))
    assert back.parts == sprite.parts and all(isinstance(p, Part) for p in back.parts)
    assert back.parts[1].color == (0.8, 0.8, 0.9, 1.0) and back.parts[1].end == (1.4, 0.0)
