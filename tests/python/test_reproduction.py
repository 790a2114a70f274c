"""The thesis' Chapter 3-4 statements that hydrolink reproduces stay reproduced."""

import pytest

from hydrolink.thesis import reproduction

# The rankings that hold today (docs/reproduction.md); the first three are the examples.
HOLDING = [
    "steady_turn_ic1_lowest_peak_roll", "out_of_phase_ic2_lowest_roll", "step_arb_raises_roll_acc",
    "steady_turn_ic3_second", "steady_turn_arb_third", "steady_turn_ic2_largest_of_ic",
    "steady_turn_unconnected_largest_roll_rate", "steady_turn_ic1_smallest_roll_rate",
    "steady_turn_unconnected_largest_steady_axle_roll", "steady_turn_axle_peak_ic1_lowest",
    "lane_change_interconnected_limit_roll", "lane_change_unconnected_largest_axle_roll", "lane_change_unconnected_lags",
    "in_phase_ic1_like_unconnected", "in_phase_ic3_decays_faster_than_ic2", "out_of_phase_ic2_lowest_roll_acc",
    "out_of_phase_ic1_largest_roll_acc", "out_of_phase_arb_no_influence", "out_of_phase_ic3_slightly_above_arb",
    "step_unconnected_ic1_larger_vertical_acc", "step_ic2_decays_slowest", "tr_unconnected_ic1_lowest_bounce_peak",
    "tr_ic3_between_ic1_ic2", "tr_unconnected_ic1_excessive_wheel_hop", "tr_ic1_smallest_roll_peak",
    "tr_ic2_largest_roll_peak", "tr_ic3_below_arb_at_resonance", "tr_ic3_above_arb_beyond_1_3",
    "static_arb_largest_roll_stiffness", "static_ic3_stiffer_in_roll_than_ic1_ic2", "static_rates_alike",
    "static_roll_stiffness_falls", "damping_ic3_roll_over_three_times",
]


@pytest.fixture(scope="module")
def data():
    return reproduction.compute(progress=False)


def test_rankings_hold(data):
    rows = {r.key: r for r in reproduction.rankings(data)}
    assert set(HOLDING) <= set(rows)
    failing = [f"{k}: {rows[k].ours}" for k in HOLDING if not rows[k].holds]
    assert not failing, failing


def test_steady_turn_rolls_of_sec_4_3_1(data):
    st = data["summary"]["steady_turn"]
    assert st["unconnected"]["final_roll"] == pytest.approx(0.065, rel=0.03)
    for n in ("IC-1", "IC-2", "IC-3"):
        assert st[n]["final_roll"] == pytest.approx(0.038, rel=0.03)


def test_table_4_2_is_reproduced_without_the_gravity_roll_moment(data):
    verdict = reproduction.gravity_verdict(data)
    assert verdict[False] < 0.03 < verdict[True]


def test_every_gap_names_a_cause(data):
    for row in reproduction.numbers(data):
        if row.relative is not None and abs(row.relative) > reproduction.AGREE:
            assert row.cause, row.quantity


def _table_after(lines, heading, first):
    """{chapter: [ints]} from the Markdown table that follows ``heading`` in the report."""
    i = next(i for i, l in enumerate(lines) if l.startswith(heading))
    out = {}
    for line in lines[i:]:
        if line.startswith(f"| {first} |") or (out and line.startswith("| 5 |")):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            out[cells[0]] = [int(c) for c in cells[1:]]
        elif out and not line.startswith("|"):
            break
    return out


def test_the_reports_counts_are_regenerated_not_typed(data):
    """docs/reproduction.md's summary counts (both readings, per chapter) are what a run of
    `scenarios/reproduce_thesis.py --identify` gives now: recompute them and compare."""
    from pathlib import Path

    from hydrolink.thesis import readings

    b = readings.both_readings(data, reproduction.compute5(progress=False))
    lines = (Path(__file__).resolve().parents[2] / "docs" / "reproduction.md").read_text().splitlines()
    numbers = _table_after(lines, "| chapter | numbers |", "3-4")
    ranks = _table_after(lines, "| chapter | rankings |", "3-4")
    for chapter in ("3-4", "5"):
        assert numbers[chapter] == [b["tally"][chapter][c] for c in readings.TALLY_COLUMNS], chapter
        assert ranks[chapter] == [b["tally_rankings"][chapter][c] for c in readings.TALLY_RANKING_COLUMNS], chapter
    for t in b["tally"].values():
        assert t["numbers"] == t["calibration"] + t["prediction"] + t["other"]
    assert sum(t["calibration"] for t in b["tally"].values()) == sum(len(f.lost.calibration) for f in b["fits"])
    by_input = readings.tally_by_input(b)
    for k in ("calibration", "prediction"):
        assert sum(c[k] for c in by_input.values()) == sum(t[k] for t in b["tally"].values()), k


def test_lift_off_changes_the_bumps_not_the_thesis_rows(data):
    """The report's lift-off section: the thesis' rows keep the tyre that pulls; with
    lift-off every tyre load stays >= 0, the 0.05 m bumps lift wheels off, the step does not."""
    assert not any(r.config.tyre_lift_off for s in reproduction.LIFT_OFF_STUDIES for r in data["runs"][s].values())
    push = reproduction.lift_off_runs(data)
    assert all(r.config.tyre_lift_off for runs in push.values() for r in runs.values())
    rows = reproduction.lift_off_effect(data, push)
    assert len(rows) == 3 * 5
    for r in rows:
        assert r["min_load_push"] >= -1e-6, r
        if r["study"] == "in_phase_bump":
            assert r["min_load_pull"] < 0.0 and r["pulling"] > 0.0 and r["off_ground"] >= r["pulling"], r
        if r["study"] == "right_wheel_step":
            assert r["off_ground"] == 0.0 and r["push"] == pytest.approx(r["pull"], rel=1e-6), r
    pairs = reproduction.lift_off_text_rankings(data, push)
    assert pairs and all(a.key == b.key and a.key.startswith(reproduction.LIFT_OFF_RANKING_PREFIXES) for a, b in pairs)
