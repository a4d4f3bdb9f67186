"""FS-Hinf, the robust suppression law (rig/aero/robust_suppression.py): designed by the worst-case
iteration over the frequency family and the bag set's vertices, offered only where its loop decays
at every member of that set."""

from __future__ import annotations

import numpy as np
import pytest

from rig.aero import robust_suppression as R, suppression as S

V_DESIGN = 31.24  # m/s: just above configuration 0's V_f (31.13), where the nominal design left configuration 3 growing (README)
V_LOW = 29.5  # m/s: below configuration 0's V_f, above the bag set's open-loop worst case (28.96, README)
HEAVY_AFT = "left 2.4858 kg at 0.4568 m, chord 0.7696; right 2.4858 kg at 0.4568 m, chord 0.7696"


@pytest.fixture(scope="module")
def design(prm, configs, emulation_model):
    return R.design_set(prm, configs, emulation_model[0])


def test_the_family_member_is_the_margins_frequency_family(emulation_model):
    em, _ = emulation_model
    U = S.design_U()
    m = R.member(em, U, 1.0)
    basis = em.tm.basis
    for k, name in enumerate(basis.names):
        want = basis.frequencies_hz[k] * (1 + U.get(name, 0.0))
        assert m.tm.basis.frequencies_hz[k] == pytest.approx(want, rel=1e-12)
        assert np.sqrt(m.tm.basis.K[k, k]) / (2 * np.pi) == pytest.approx(want, rel=1e-9)
    assert R.member(em, U, 0.0).tm.basis.K == pytest.approx(basis.K)


def test_the_design_set_is_the_family_and_the_bag_sets_four_loaded_vertices(design, emulation_model):
    """The heaviest bag at both ends of the span and chord ranges, both wings alike: four members,
    each the bags' own matrices on the nominal modes (heavier than the bare article's)."""
    assert [n.startswith("left 2.4858 kg") for n, _ in design.vertices] == [True] * 4
    assert HEAVY_AFT in dict(design.vertices)
    np.testing.assert_array_equal(design.deltas, R.FAMILY)
    members = design.members(emulation_model[0])
    assert len(members) == len(R.FAMILY) + 4
    M0 = emulation_model[0].tm.basis.M
    for _, b in design.vertices:
        assert np.trace(b.M) > np.trace(M0)


def test_fs_hinf_decays_at_every_member_of_the_set_where_the_nominal_design_does_not(design, emulation_model):
    """At the design speed the robust law's loop decays at every member (the family's delta in
    [0, 1] and the bag set's vertices), each on its own model in the rig's sampled loop; the first
    synthesis was on the member whose open loop grows fastest; FS-Hinf-nominal grows at the heavy
    end of the family."""
    em, aero = emulation_model
    rho = aero["density"]
    law, d = R.hinf_worst_case(em, V_DESIGN, rho, design)
    assert (law.n_inputs, law.n_outputs, law.name) == (4, 2, "FS-Hinf")
    members = design.members(em)
    open_loop = {n: R.open_loop_growth(m, V_DESIGN, rho) for n, m in members.items()}
    assert open_loop["delta 0"] > 0  # above V_f: the nominal plant grows too
    assert d.tried[0] == max(open_loop, key=open_loop.get) and d.member == d.tried[-1]
    assert len(set(d.tried)) == len(d.tried) <= R.MAX_DESIGNS
    assert set(d.growth) == set(members) and max(d.growth.values()) < 0, d.growth
    assert d.growth == R.set_growth(members, V_DESIGN, rho, law)
    nominal, _ = S.hinf(em, V_DESIGN, rho, design.U)
    assert R.family_growth(em, V_DESIGN, rho, nominal, design.U)[-1] > 0


def test_below_the_nominal_flutter_speed_fs_hinf_holds_the_heavy_aft_loading(design, emulation_model):
    """Below configuration 0's V_f every family member is stable in the open loop, but the bag set's
    heaviest aft loading on both wings grows: the law designed there decays on it (the family alone
    would not see it: designed on the family only, the same synthesis leaves it growing)."""
    em, aero = emulation_model
    rho = aero["density"]
    members = design.members(em)
    assert max(R.open_loop_growth(R.member(em, design.U, d), V_LOW, rho) for d in R.FAMILY) < 0
    assert R.open_loop_growth(members[HEAVY_AFT], V_LOW, rho) > 0
    law, d = R.hinf_worst_case(em, V_LOW, rho, design)
    assert d.tried[0] == HEAVY_AFT and max(d.growth.values()) < 0
    family_only, _ = S.hinf(R.member(em, design.U, R.worst_member(em, V_LOW, rho, design.U)), V_LOW, rho, design.U, name="FS-Hinf")
    assert S.growth(S.closed_loop_poles(members[HEAVY_AFT], V_LOW, rho, family_only))[0] > 0


def test_fs_hinf_refuses_a_design_that_the_set_defeats(design, emulation_model, monkeypatch):
    """A law whose loop grows at a member is not offered (DesignLimitError, as a speed without an
    admissible controller): here the synthesis replaced by the open loop's zero controller, whose
    worst member is always the open loop's: the iteration then walks the open loop's order, each
    member once, ``MAX_DESIGNS`` syntheses."""
    from rig.experiment import DiscreteController

    em, aero = emulation_model
    zero = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)), S.DT, name="zero")
    calls = []
    monkeypatch.setattr(S, "hinf", lambda *a, **k: (calls.append(a[0]) or zero, 1.0))
    with pytest.raises(S.DesignLimitError, match="no design of the worst-case iteration"):
        R.hinf_worst_case(em, V_DESIGN, aero["density"], design)
    assert len(calls) == R.MAX_DESIGNS and len({id(m) for m in calls}) == R.MAX_DESIGNS


def test_the_suite_offers_both_hinf_laws_and_fs_hinf_needs_its_design_set(emulation_model):
    assert {"FS-Hinf", "FS-Hinf-nominal"} <= set(S.NAMES)
    em, aero = emulation_model
    law = S.scheduled("FS-Hinf-nominal", em, em, aero["density"])(V_DESIGN)
    assert law.name == "FS-Hinf-nominal"
    with pytest.raises(ValueError, match="design set"):
        S.scheduled("FS-Hinf", em, em, aero["density"])


def test_fs_hinf_holds_configuration_3_where_the_nominal_design_let_it_grow(design, emulation_model):
    """Issue 17's unmet cell on the model: configuration 3's own loop (its sandbags, its model) at
    31.24 m/s with each law designed on configuration 0: FS-Hinf decays, FS-Hinf-nominal grows."""
    em, aero = emulation_model
    rho = aero["density"]
    _, model = S.configuration_models()
    cfg3 = model(3)
    assert R.open_loop_growth(cfg3, V_DESIGN, rho) > 0
    robust, _ = R.hinf_worst_case(em, V_DESIGN, rho, design)
    nominal, _ = S.hinf(em, V_DESIGN, rho, design.U)
    assert S.growth(S.closed_loop_poles(cfg3, V_DESIGN, rho, robust))[0] < 0
    assert S.growth(S.closed_loop_poles(cfg3, V_DESIGN, rho, nominal))[0] > 0


def test_fs_hinf_is_the_family_rule_and_fs_hinf_set_is_opt_in(prm, configs, emulation_model):
    """FS-Hinf's design set is the frequency family alone, and where its first synthesis (on the
    family's fastest-growing member) decays over the family the law is that synthesis; FS-Hinf-set
    is in the suite, not among a campaign's default loops."""
    from rig.campaign import flutter_campaign as fc

    em, aero = emulation_model
    rho = aero["density"]
    fam = R.design_set(prm, configs, em, name="FS-Hinf")
    assert fam.vertices == () and len(fam.members(em)) == len(R.FAMILY)
    law, d = R.hinf_worst_case(em, V_DESIGN, rho, fam)
    first = R.worst_member(em, V_DESIGN, rho, fam.U)
    assert d.tried == (f"delta {first:g}",)
    ref, _ = S.hinf(R.member(em, fam.U, first), V_DESIGN, rho, fam.U, name="FS-Hinf")
    for x in ("A", "B", "C", "D"):
        np.testing.assert_array_equal(getattr(law, x), getattr(ref, x))
    assert "FS-Hinf-set" in S.NAMES and "FS-Hinf-set" not in fc.default_controllers()
    with pytest.raises(ValueError, match="expected one of"):
        R.design_set(prm, configs, em, name="FS-Hinf-nominal")
