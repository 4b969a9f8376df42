"""Shot lists (core.requests.shot_list): paths relative to the list, every problem named
by key and line before any shot starts."""

from __future__ import annotations

import pytest

from pathglide.core.errors import SpecError
from pathglide.core.requests.shot_list import parse_shot_list, read_shot_list

LIST = """\
[defaults]
spec = "bake.toml"

[[shot]]
input = "shots/sh010.blend"
output = "baked/sh010.blend"

[[shot]]
input = "shots/sh020.blend"
output = "baked/sh020.blend"
spec = "sh020.toml"
"""


def test_shots_in_order_with_their_paths_relative_to_the_list(tmp_path):
    listed = parse_shot_list(LIST, tmp_path, "show.toml")
    assert [s.index for s in listed.shots] == [0, 1] and [s.line for s in listed.shots] == [4, 8]
    first, second = listed.shots
    assert first.input == tmp_path / "shots/sh010.blend" and first.output == tmp_path / "baked/sh010.blend"
    assert first.spec == tmp_path / "bake.toml" and second.spec == tmp_path / "sh020.toml"
    assert first.name == "sh010"
    (tmp_path / "show.toml").write_text(LIST)
    assert read_shot_list(tmp_path / "show.toml").shots == listed.shots


@pytest.mark.parametrize("text, match", [
    ("[[shot]\ninput = 1\n", r"show.toml: not TOML: .*line 1"),
    ("[defaults]\nspec = 'a.toml'\n", r"no shots; add one or more \[\[shot\]\]"),
    ('[[shot]]\ninput = "a.blend"\n', r"line 1 \(\[\[shot\]\] 0\): no `output`"),
    ('[[shot]]\noutput = "b.blend"\nspec = "s.toml"\n', r"line 1 \(\[\[shot\]\] 0\): no `input`"),
    ('[[shot]]\ninput = "a.blend"\noutput = "b.blend"\n', r"no `spec`; give the shot one, or a default"),
    ('[[shot]]\ninput = "a.blend"\noutput = "b.blend"\nspec = "s.toml"\nprority = 1\n',
     r"line 5: unknown key 'prority' in \[\[shot\]\] 0"),
    ('[defaults]\nspek = "s.toml"\n[[shot]]\ninput = "a.blend"\noutput = "b.blend"\n',
     r"line 2: unknown key 'spek' in \[defaults\] \(did you mean 'spec'\?\)"),
    ('shots = 3\n[[shot]]\ninput = "a.blend"\noutput = "b.blend"\nspec = "s.toml"\n',
     r"line 1: unknown table or key 'shots' \(did you mean 'shot'\?\)"),
    ('[defaults]\nspec = "s.toml"\n[[shot]]\ninput = "a.blend"\noutput = "out.blend"\n'
     '[[shot]]\ninput = "b.blend"\noutput = "./out.blend"\n',
     r"line 6: shots 0 \(line 3\) and 1 both write"),
    ('[defaults]\nspec = "s.toml"\n[[shot]]\ninput = "a.blend"\noutput = "b.blend"\n'
     '[[shot]]\ninput = "b.blend"\noutput = "c.blend"\n',
     r"line 3: shot 0 writes the input of shot 1 \(line 6\); inputs are never changed"),
    ('[[shot]]\ninput = "a.blend"\noutput = "a.blend"\nspec = "s.toml"\n', r"shot 0 writes its own input"),
    ('[[shot]]\ninput = "a.blend"\noutput = "b.png"\nspec = "s.toml"\n', r"`output` must be a .blend file"),
    ('[[shot]]\ninput = 5\noutput = "b.blend"\nspec = "s.toml"\n', r"`input` must be a file name, got 5"),
])
def test_a_list_stated_badly_is_named_by_key_and_line(tmp_path, text, match):
    with pytest.raises(SpecError, match=match):
        parse_shot_list(text, tmp_path, "show.toml")


def test_an_unreadable_list_is_named(tmp_path):
    with pytest.raises(SpecError, match="nothing.toml: cannot read it"):
        read_shot_list(tmp_path / "nothing.toml")
    (tmp_path / "binary.toml").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(SpecError, match="binary.toml: cannot read it"):
        read_shot_list(tmp_path / "binary.toml")
