"""The claim record: outcomes, sections, the "(not in the paper)" mark, and the step rule."""

import numpy as np
import pytest

from sdesim.claims import verdict as V


def test_claim_refuses_unknown_outcome_and_section():
    with pytest.raises(ValueError, match="outcome"):
        V.Claim("c", "holds mostly", "e")
    with pytest.raises(ValueError, match="section"):
        V.Claim("c", V.HOLDS, "e", section="Fig. 9")


def test_not_in_the_paper_is_marked_and_the_verdict_joins_the_qualifier():
    c = V.Claim("x", V.PART, "ev", ": at 2 of 3", V.FIG6, in_paper=False)
    assert c.text == "(not in the paper) x"
    assert c.verdict == "holds in part: at 2 of 3"
    assert c.row() == "| (not in the paper) x | holds in part: at 2 of 3 | ev |"
    assert c.as_dict()["outcome"] == V.PART and not c.as_dict()["in_paper"]
    assert V.Claim("y", V.HOLDS, "e", section=V.FIG2).text == "y"


def test_by_section_follows_the_paper():
    cs = [
        V.Claim("c", V.HOLDS, "e"),
        V.Claim("b", V.HOLDS, "e", section=V.FIG6),
        V.Claim("a", V.HOLDS, "e", section=V.FIG2),
        V.Claim("a2", V.HOLDS, "e", section=V.FIG2),
    ]
    groups = V.by_section(cs)
    assert [s for s, _ in groups] == [V.FIG2, V.FIG6, V.CROSS_CHECKS]
    assert [c.claim for c in groups[0][1]] == ["a", "a2"]


def test_steps_ignore_changes_within_the_tolerance_and_rank_nan_on_top():
    s = V.steps([0.1, 0.2, 0.2 + 1e-9, 0.1, np.nan, np.nan, 0.3])
    assert s.tolist() == [1, 0, -1, 1, 0, -1]
    # the tolerance is the report's resolution: a step of 2e-4 counts, 5e-5 does not
    assert V.steps([0.1, 0.1002, 0.10025]).tolist() == [1, 0]


def test_a_claim_not_judged_carries_its_reason_and_the_keys_only_grow():
    c = V.Claim("x", V.NOT_JUDGED, "ev", ": no gammas", V.FIG6)
    assert c.reason == "no gammas" and c.verdict == "not judged: no gammas"
    d = c.as_dict()
    keys = ["claim", "outcome", "verdict", "evidence", "section", "in_paper"]
    assert list(d)[: len(keys)] == keys and d["reason"] == "no gammas"
    assert V.Claim("y", V.HOLDS, "e", ": at 3").reason == ""
