"""Two-hand plans through the Python module: both hands' fields on every pair."""

import numpy as np
import pytest

import graspsim
from conftest import SCENES

GRASPS = 12  # samples per hand of the beam: a few, enough for pairs in force closure


@pytest.fixture(scope="module")
def beam():
    return graspsim.load_scene(str(SCENES / "beam_two_hands.yaml"))


@pytest.fixture(scope="module")
def beam_pairs(beam):
    return graspsim.plan(beam, grasps=GRASPS, threads=1)


def test_a_two_hand_plan_names_both_hands_and_their_sides(beam_pairs):
    assert beam_pairs.side == "right"
    second = beam_pairs.second_hand
    assert second is not None
    assert second["side"] == "left"
    assert second["grip"] == "Cylindrical Power Grip"
    assert len(second["dof_names"]) > 0


def test_every_pair_has_both_hands_and_its_contacts_are_their_union(beam_pairs):
    assert len(beam_pairs.grasps) > 0
    assert beam_pairs.grasps[0].usable, beam_pairs.grasps[0].rejection
    dof = len(beam_pairs.second_hand["dof_names"])
    for g in beam_pairs.grasps:
        first, second = g.hands
        assert g.second_hand.id == second.id
        assert g.hand_gap is not None
        # the first hand is the grasp's own fields
        np.testing.assert_array_equal(first.position, g.position)
        np.testing.assert_array_equal(first.joints, g.joints)
        assert first.grip == g.grip
        assert second.grip == "Cylindrical Power Grip"
        assert second.position.shape == (3,) and second.quaternion.shape == (4,)
        assert second.matrix.shape == (4, 4) and second.joints.shape == (dof,)
        assert not np.array_equal(first.position, second.position)
        # contacts: the first hand's, then the second's
        union = [*first.contacts, *second.contacts]
        assert len(g.contacts) == len(union)
        for c, u in zip(g.contacts, union):
            np.testing.assert_array_equal(c.position, u.position)
            np.testing.assert_array_equal(c.normal, u.normal)
            assert c.link == u.link


def test_a_one_hand_plan_has_no_second_hand(cylinder_path):
    r = graspsim.plan(graspsim.load_scene(str(cylinder_path)), grasps=4, threads=1)
    assert r.second_hand is None
    assert all(g.hands == [] and g.second_hand is None and g.hand_gap is None for g in r.grasps)


def test_shake_holds_the_best_pair_with_both_hands(beam, beam_pairs):
    shaken = graspsim.shake(beam, beam_pairs, top=1, threads=1)
    assert len(shaken) == 1 and shaken[0].hands
    assert shaken[0].shake is not None and shaken[0].shake.slip_m >= 0
