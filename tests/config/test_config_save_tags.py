"""A save holding entities of a tag this process never spawned still loads (the tag types exist from the start)."""
import os
import subprocess
import sys
import textwrap
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

GAME = """
[game]
name = "tagsave"
[world]
width = 20.0
height = 20.0
[prefabs.thing]
radius = 0.3
tags = ["Gizmo_{n}"]
"""


def test_a_save_with_a_tag_not_yet_spawned_here_loads_in_a_fresh_process(tmp_path):
    # a tag name unique to this test, so no other test in this process has registered it
    cfg = tmp_path / "world.toml"
    cfg.write_text(GAME.format(n=tmp_path.name.replace("-", "_")))
    save = tmp_path / "a.save"
    script = textwrap.dedent(f"""
        import sys
        from popecs.config.game import ConfiguredGame
        game = ConfiguredGame({str(cfg)!r})
        if sys.argv[1] == "save":
            game.prefabs.spawn("thing", (1.0, 2.0))
            game.step()
            game.save({str(save)!r})
        else:
            game.load({str(save)!r})  # no 'thing' was ever spawned in this process
            print(game.world.entity_count())
    """)
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    subprocess.run([sys.executable, "-c", script, "save"], check=True, env=env, capture_output=True, timeout=600)
    loaded = subprocess.run([sys.executable, "-c", script, "load"], env=env, capture_output=True, text=True,
                            timeout=600)
    assert loaded.returncode == 0, loaded.stderr[-2000:]
    assert loaded.stdout.strip() == "1"


FORCES = """
[game]
name = "typo"
[world]
width = 20.0
height = 20.0
[forces.f]
{force}
[prefabs.ship]
tags = ["Player"]
[prefabs.shot]
tags = ["Bullet"]
[prefabs.sun]
forces = ["f"]
"""


def test_a_force_aimed_at_a_tag_or_name_no_prefab_has_is_warned_about_with_a_suggestion(tmp_path, caplog):
    from popecs.config.loader import load_config

    cases = {
        'type = "seek"\ntarget = "nearest"\ntag = "Bulet"': ("[forces.f.tag]", "did you mean 'Bullet'"),
        'type = "evade"\ntag = "Bulett"': ("[forces.f.tag]", "did you mean 'Bullet'"),
        'type = "object_gravity"\ntarget = "entity"\nname = "son"': ("[forces.f.name]", "did you mean 'sun'"),
    }
    path = tmp_path / "world.toml"
    for force, (key, words) in cases.items():
        path.write_text(FORCES.format(force=force))
        caplog.clear()
        with caplog.at_level("WARNING", logger="popecs.config"):
            load_config(path)
        assert any(key in r.message and words in r.message for r in caplog.records), caplog.text
    path.write_text(FORCES.format(force='type = "seek"\ntarget = "nearest"\ntag = "Bullet"'))
    caplog.clear()
    with caplog.at_level("WARNING", logger="popecs.config"):
        assert load_config(path).forces["f"]["tag"] == "Bullet"
    assert not [r for r in caplog.records if "forces.f" in r.message]
