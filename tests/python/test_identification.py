"""The identification of the thesis' lost inputs (issue 19): a fit recovers an input it
did not see, calibration and prediction rows never mix, the bounds hold, and the cause
checks can say no."""

import dataclasses
import math

import pytest

from hydrolink.thesis import causes, identification as idf, reproduction


def _lost(name):
    return next(l for l in idf.LOST_INPUTS if l.name == name)


def test_printed_precision_is_half_the_last_digit():
    assert idf.printed_precision(0.14) == pytest.approx(0.005)
    assert idf.printed_precision(1.5) == pytest.approx(0.05)
    assert idf.printed_precision(1.24) == pytest.approx(0.005)
    assert idf.printed_precision(2.0) == pytest.approx(0.5)
    assert idf.sigma(1.24) == pytest.approx(0.0124)  # at least 1 %: read off a figure


def test_calibration_and_prediction_never_mix():
    fits = [idf.Fit(l, l.defaults(), {}, [], {}, {}, {}, 0.0, 0, 0, 0.0) for l in idf.LOST_INPUTS]
    seen = set()
    for lost in idf.LOST_INPUTS:
        keys = {r.key for r in lost.rows(lost.defaults())}
        assert set(lost.calibration) <= keys, lost.name  # calibrated on its own rows
        assert len(lost.calibration) >= sum(p.fitted for p in lost.parameters), lost.name  # not underdetermined
        assert not seen & set(lost.calibration)
        seen |= set(lost.calibration)
        for k in keys - set(lost.calibration):
            assert idf.role(k, fits) == "prediction", k
        for k in lost.calibration:
            assert idf.role(k, fits) == "calibration", k
    assert idf.role("table_4_1_damped_sprung_IC-3", fits) == ""


def test_every_default_lies_within_its_bounds():
    for lost in idf.LOST_INPUTS:
        for p in lost.parameters:
            assert p.lower < lost.defaults()[p.name] < p.upper, (lost.name, p.name)
            assert p.reason


def test_the_fit_recovers_a_step_it_did_not_see():
    """Thesis numbers made from a known rounded step (0.03 m, rate 12 1/s): the fit, started
    from the documented default, finds that step again within its stated uncertainty."""
    lost = _lost("rounded step")
    truth = {r.key: r.ours for r in lost.rows({"height": 0.03, "rate": 12.0})}
    synthetic = dataclasses.replace(lost, rows=lambda ov: [dataclasses.replace(r, thesis=truth[r.key])
                                                            for r in lost.rows(ov)])
    fit = idf.fit(synthetic, starts=1, max_nfev=25)
    assert fit.identifiable and fit.dof == 2
    assert fit.values["height"] == pytest.approx(0.03, rel=0.01)
    assert fit.values["rate"] == pytest.approx(12.0, rel=0.02)
    assert fit.chi2 < 1e-3
    for p in lost.parameters:
        assert p.lower <= fit.values[p.name] <= p.upper
        assert 0 < fit.std[p.name] < math.inf
    # the predictions (multi-stage rows) come out as the truth's, never having been fitted
    for k, sd in fit.prediction_std.items():
        assert math.isfinite(sd)
    rows = {r.key: r for r in synthetic.rows(fit.values)}
    assert rows["c5_step_roll_acceleration_multistage"].relative == pytest.approx(0.0, abs=0.01)


def test_amplitude_check_can_refute():
    assert causes.amplitude_check(1.0, {0.005: 1.1, 0.01: 1.05, 0.013: 1.04}).supported is False
    assert causes.amplitude_check(1.0, {0.005: 1.1, 0.01: 1.05, 0.013: 0.99}).supported is True
    assert causes.amplitude_check(1.0, {0.005: 1.1, 0.01: 1.015}).supported is True


def test_reading_check_uses_the_printed_digit():
    row = reproduction.Row("Sec 5.2.2", "x", 1.9, 1.94, "Hz", "read off Fig 5.7 by the thesis", key="k")
    assert causes.reading_check(row).supported is True
    assert causes.reading_check(dataclasses.replace(row, ours=1.96)).supported is False


def test_the_amplitude_checks_grid_reads_the_reports_peaks():
    """The amplitude checks sweep a shorter grid than the report (0.5-8 Hz): at the
    report's own 0.01 m it finds the same resonances, so its other amplitudes compare."""
    from hydrolink.analysis.frequency_response import resonances, transmissibility
    from hydrolink.config import preset
    from hydrolink.thesis import studies

    cfg = preset("IC-3")
    # The report's sweep settings (every frequency from rest), as causes.py sweeps them.
    full = resonances(transmissibility(cfg, studies.SWEEP_FREQUENCIES, "bounce", 0.01, progress=False,
                                       **studies.SWEEP_SETTINGS))
    short = resonances(transmissibility(cfg, causes.CHECK_FREQUENCIES, "bounce", 0.01, progress=False,
                                        **studies.SWEEP_SETTINGS))
    assert short.sprung.frequency == pytest.approx(full.sprung.frequency, rel=1e-9)
    assert short.unsprung.frequency == pytest.approx(full.unsprung.frequency, rel=1e-9)
    assert short.sprung.value == pytest.approx(full.sprung.value, rel=1e-9)
