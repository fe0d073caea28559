""".skin files: surface -> shader lines, tag lines, case-insensitive names; every real player's skins parse."""
from __future__ import annotations

from md3_testdata import PLAYERS, RAPH, real_path
from popecs.md3 import load, parse_skin
from popecs.md3.skins import load_skin_file, skin_names


def test_parse_skin():
    skin = parse_skin("h_Head,models/players/x/head.tga\r\ntag_head,\n\n// comment\nu_torso,\"a/b.tga\"\n"
                      "l_lower\ntag_weapon")
    assert skin.surfaces == {"h_head": "models/players/x/head.tga", "u_torso": "a/b.tga"}
    assert skin.tags == ["tag_head", "tag_weapon"]
    assert skin.shader_for("H_HEAD") == "models/players/x/head.tga" and skin.shader_for("nothing") is None
    assert skin.warnings == ["line 6: surface 'l_lower' has no shader (ignored)"]


def test_every_real_skin_parses_and_names_the_models_surfaces():
    warned = {}
    for folder in [*PLAYERS.values(), RAPH]:
        root = real_path(folder)
        skins = sorted(root.glob("*.skin"))
        assert skins
        for path in skins:
            skin = load_skin_file(path)
            if skin.warnings:
                warned[path.name] = skin.warnings
            part = path.name.split("_", 1)[0]
            model_path = root / f"{part}.md3"
            if not model_path.is_file():
                continue  # raph has no upper.md3 here
            model = load(model_path)
            names = {s.name.lower() for s in model.surfaces}
            assert set(skin.surfaces) <= names | {"u_detect"}, path  # zveeep's upper skins name a surface it lacks
            assert all(t.lower().startswith("tag_") for t in skin.tags), path  # (a head skin may list tag_head)
    # the one oddity (beret's two skins): a surface line with an empty right side (it then wears its own shader)
    empty = ["line 2: surface 'u_vest' has no shader (ignored)"]
    assert warned == {"upper_cooldude.skin": empty, "upper_macho.skin": empty}
    major = real_path(PLAYERS["major"])
    assert skin_names(major, "head") == ["blue", "default", "leth", "red"]
    head = load_skin_file(major / "head_default.skin")  # ends with "tag_head" and no comma
    assert head.surfaces == {"h_head": "models/players/major/head.tga"} and head.tags == ["tag_head"]
