import pickle

import pytest

from tscobs import FeatureSpace
from tscobs.errors import InvalidMaskError, UnknownGroupError


@pytest.fixture
def space() -> FeatureSpace:
    return FeatureSpace(["x", "y", "t"])


@pytest.mark.parametrize(
    ("spec", "text", "bits"),
    [
        ("x+y", "x+y", "110"),
        ("y+x", "x+y", "110"),
        (" t + x ", "x+t", "101"),
        ("110", "x+y", "110"),
        ("001", "t", "001"),
        ("none", "none", "000"),
        ("NONE", "none", "000"),
        ("000", "none", "000"),
        ("all", "x+y+t", "111"),
        (["t", "y"], "y+t", "011"),
        ((), "none", "000"),
    ],
)
def test_parse_and_print(space, spec, text, bits):
    mask = space.mask(spec)
    assert str(mask) == text
    assert mask.bitstring == bits
    assert space.mask(str(mask)) == mask
    assert space.mask(mask.bitstring) == mask


def test_unknown_group_names_it_and_lists_valid(space):
    with pytest.raises(
        UnknownGroupError, match=r"unknown feature group 'z'; valid: x, y, t"
    ):
        space.mask("x+z")
    with pytest.raises(UnknownGroupError, match="'speed'"):
        space.mask(["speed"])


@pytest.mark.parametrize("bad", ["", "   ", "x+", "+y"])
def test_empty_names_are_rejected(space, bad):
    with pytest.raises(InvalidMaskError):
        space.mask(bad)


def test_bitstring_of_wrong_length(space):
    with pytest.raises(InvalidMaskError, match="has 2 digits; the space has 3 groups"):
        space.mask("11")


def test_neighbours_flip_one_group_in_space_order(space):
    assert [str(m) for m in space.mask("x").neighbours()] == ["none", "x+y", "x+t"]
    for mask in space.masks():
        ns = mask.neighbours()
        assert len(ns) == 3
        assert all(
            sum(a != b for a, b in zip(mask.bits, n.bits, strict=True)) == 1 for n in ns
        )


def test_enumeration_is_complete_and_ordered(space):
    masks = space.masks()
    assert [m.bitstring for m in masks] == [
        "000",
        "001",
        "010",
        "011",
        "100",
        "101",
        "110",
        "111",
    ]
    assert len(set(masks)) == 8
    assert sorted(masks) == masks


def test_masks_are_values(space):
    a, b = space.mask("x+y"), FeatureSpace(["x", "y", "t"]).mask("110")
    assert a == b and hash(a) == hash(b)
    assert a != FeatureSpace(["x", "y", "z"]).mask("110")
    assert len(a) == 2 and "x" in a and "t" not in a
    assert space.mask("none").is_empty
    assert pickle.loads(pickle.dumps(a)) == a


def test_mask_of_another_space_is_refused(space):
    other = FeatureSpace(["a", "b"]).mask("a")
    with pytest.raises(InvalidMaskError, match="belongs to"):
        space.mask(other)


@pytest.mark.parametrize(
    ("groups", "match"),
    [
        ([], "at least one group"),
        (["x", "x"], "duplicate group names: x"),
        (["all"], "reserved"),
        (["every"], "reserved"),
        (["All", "b"], "reserved"),
        (["NONE"], "reserved"),
        (["1x"], "invalid group name"),
        (["a+b"], "invalid group name"),
    ],
)
def test_bad_spaces(groups, match):
    with pytest.raises(InvalidMaskError, match=match):
        FeatureSpace(groups)
