"""The Python package against the command line on the same input (docs/python.md)."""

import csv
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

import freeboard as fb


def read_csv(path):
    """Header and rows of a CSV file, the fields kept as text."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def g15(x):
    """A number as the command line writes it (%.15g)."""
    return "%.15g" % x


def write_motions(path, cells, rows=240, dt=0.1, seed=3, zeta_scale=2.2):
    """A synthetic motion record with per-cell elevations and no accelerations (so that both
    sides take the same finite differences)."""
    rng = np.random.default_rng(seed)
    t = np.arange(rows) * dt + 0.05 * rng.random(rows).cumsum() * 0.01
    w = 2 * np.pi / 5.2
    eta3 = 0.6 * np.sin(w * t)
    eta4 = 0.02 * np.sin(w * t + 0.4)
    eta5 = 0.015 * np.cos(0.8 * w * t)
    zeta = zeta_scale * np.sin(w * t[:, None] - 0.1 * np.arange(cells)[None, :] + 0.3)
    header = ["t", "eta3", "eta4", "eta5"] + [f"zeta_{i + 1}" for i in range(cells)]
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(header)
        for r in range(rows):
            out.writerow([repr(v) for v in (t[r], eta3[r], eta4[r], eta5[r], *zeta[r])])
    return path


# ---- deck cells and loads -------------------------------------------------------------------


@pytest.mark.parametrize("which", ["default", "grid"])
def test_cells_equal_freeboard_cells(cli, tmp_path, grid_case, which):
    case = None if which == "default" else grid_case
    out = tmp_path / "cells.csv"
    cli("cells", *([case] if case else []), "--out", out)
    header, rows = read_csv(out)
    assert header == ["index", "x", "y", "deck_area", "bottom_area"]
    cells = fb.Deck.from_case(case).cells
    assert len(cells) == len(rows)
    for i, row in enumerate(rows):
        assert row == [str(i + 1), g15(cells.x[i]), g15(cells.y[i]), g15(cells.deck_area[i]),
                       g15(cells.bottom_area[i])]


@pytest.mark.parametrize("frame", ["freeboard", "memo", "long-x"])
def test_record_loads_equal_freeboard_loads_exactly(cli, tmp_path, grid_case, frame):
    deck = fb.Deck.from_case(grid_case)
    motions = write_motions(tmp_path / "motions.csv", deck.count)
    out = tmp_path / "loads.csv"
    cli("loads", grid_case, "--motions", motions, "--out", out, "--frame", frame)
    header, rows = read_csv(out)

    # Through the package's own reader, and from arrays: the same doubles.
    from_file = deck.loads_file(motions, frame)
    record = fb.read_motions(motions, deck.count, frame)
    from_arrays = deck.loads(record["zeta"], record["eta"], record["acc"])
    assert len(rows) == len(from_file["t"]) == 240
    wet = 0
    for r, row in enumerate(rows):
        expected = dict(zip(header, row))
        for name in header:
            value = from_file[name][r]
            text = str(value) if name == "wet_cells" else g15(value)
            assert text == expected[name], (r, name)
            if name != "t":
                assert from_arrays[name][r] == value
        wet += int(expected["wet_cells"])
    assert wet > 0, "the record should put water on the deck"


def test_one_step_equals_the_record_row(grid_case, tmp_path):
    deck = fb.Deck.from_case(grid_case)
    rec = fb.read_motions(write_motions(tmp_path / "m.csv", deck.count), deck.count)
    whole = deck.loads(rec["zeta"], rec["eta"], rec["acc"], cells=True)
    for r in (0, 57, 239):
        step = deck.loads(rec["zeta"][r], rec["eta"][r], rec["acc"][r], cells=True)
        for name, value in step.items():
            np.testing.assert_array_equal(value, whole[name][r])
        assert isinstance(step["Fz"], float) and isinstance(step["wet_cells"], int)


def test_deck_from_values_equals_the_default_case():
    by_case = fb.Deck.from_case(None)
    by_values = fb.Deck(shape="circtangle", length=53.0, beam=14.9, ny=10, alpha=1.2, nu=1.8)
    zeta = np.linspace(1.0, 3.5, by_case.count)
    a = by_case.loads(zeta, [0.1, 0.01, -0.004], [0.5, 0.01, 0.0])
    b = by_values.loads(zeta, [0.1, 0.01, -0.004], [0.5, 0.01, 0.0])
    assert a == b


def test_frames_round_trip():
    v = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    body = fb.frame_motion_to_body("long-x", v)
    # The host's roll (about its x, the long axis) is freeboard's pitch; its pitch is -roll.
    assert body[4] == v[3] and body[3] == -v[4]
    np.testing.assert_array_equal(fb.frame_load_from_body("freeboard", v), v)


# ---- waves, simulate, harmonic ----------------------------------------------------------------


def test_wave_records_equal_freeboard_waves(cli, tmp_path, grid_case):
    out = tmp_path / "waves.csv"
    cli("waves", grid_case, "--duration", 30, "--dt", 0.1, "--points", "0,0;5,-12;-3.5,40",
        "--out", out)
    header, rows = read_csv(out)
    waves = fb.Waves(grid_case, duration=30)
    zeta = waves.record([0, 5, -3.5], [0, -12, 40], dt=0.1, samples=len(rows))
    expected = np.array([[float(v) for v in row] for row in rows])
    np.testing.assert_allclose(expected[:, 0], np.arange(len(rows)) * 0.1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(zeta, expected[:, 1:], rtol=1e-13, atol=1e-14)
    # The step path gives the same field.
    with waves.field([0, 5, -3.5], [0, -12, 40], step=True) as field:
        np.testing.assert_allclose(field.elevation(2.0), zeta[20], rtol=1e-9, atol=1e-11)


def test_simulate_equals_freeboard_simulate(cli, tmp_path, grid_case):
    out = tmp_path / "run"
    cli("simulate", "--format", "csv", grid_case, "--duration", 20, "--no-baseline", "--cells", "--out", out)
    header, rows = read_csv(out / "timeseries.csv")
    result = fb.simulate(grid_case, duration=20, cells=True, block=37)
    assert result.case_name == "grid"
    assert len(result.t) == len(rows) == 201
    data = np.array([[float(v) for v in row] for row in rows])
    for k, name in enumerate(header):
        if name.startswith("zeta_"):
            got = result.zeta[:, int(name[5:]) - 1]
        else:
            got = result[name]
        np.testing.assert_allclose(got, data[:, k], rtol=1e-14, atol=1e-300, err_msg=name)
    assert np.max(result["H_max"]) > 0, "the case should put water on the deck"


BRIDGE_CASE = Path(__file__).resolve().parents[2] / "tests" / "data" / "bridge_tiny" / "case.yml"


def test_read_series_netcdf_and_csv(cli, tmp_path, grid_case):
    # timeseries.nc and timeseries.csv read back through the C library give the numbers the
    # simulation computed, bit for bit (the CSV's 17 digits read back exactly).
    out = tmp_path / "series"
    cli("simulate", "--format", "both", grid_case, "--duration", 20, "--no-baseline", "--cells",
        "--out", out)
    result = fb.simulate(grid_case, duration=20, cells=True)
    nc, csv = fb.read_series(out / "timeseries.nc"), fb.read_series(out / "timeseries.csv")
    assert nc.names == csv.names and len(nc) == len(csv) == 201
    np.testing.assert_array_equal(nc.t, result.t)
    np.testing.assert_array_equal(csv.t, result.t)
    for name in nc.names:
        want = result.zeta[:, int(name[5:]) - 1] if name.startswith("zeta_") else result[name]
        np.testing.assert_array_equal(nc[name], want, err_msg=name)
        np.testing.assert_array_equal(csv[name], want, err_msg=name)
    with pytest.raises(KeyError, match="no channel 'nothing'"):
        nc["nothing"]
    with pytest.raises(fb.FreeboardIOError):
        fb.read_series(out / "absent.nc")


def test_read_series_bridge(cli, tmp_path):
    out = tmp_path / "bseries"
    cli("simulate", BRIDGE_CASE, "--duration", 20, "--no-baseline", "--out", out)
    result = fb.simulate(BRIDGE_CASE, duration=20)
    series = fb.read_series(out / "timeseries.nc")
    assert "p01_eta3" in series and "s01_My" in series
    for name in ("p01_eta3", "p03_H_max", "s02_My"):
        np.testing.assert_array_equal(series[name], result[name], err_msg=name)


def test_simulate_bridge_equals_freeboard_simulate(cli, tmp_path):
    out = tmp_path / "bridge"
    cli("simulate", "--format", "csv", BRIDGE_CASE, "--duration", 20, "--no-baseline", "--out", out)
    header, rows = read_csv(out / "timeseries.csv")
    result = fb.simulate(BRIDGE_CASE, duration=20, block=37)
    assert isinstance(result, fb.BridgeResult)
    assert result.case_name == "tiny-bridge" and result.pontoons == 3 and result.stations == 3
    assert len(result.t) == len(rows) == 201
    assert header[1:] == list(result.channels)
    data = np.array([[float(v) for v in row] for row in rows])
    # timeseries.csv holds 15 significant digits: a relative 1e-14 is its rounding.
    for k, name in enumerate(header):
        np.testing.assert_allclose(result[name], data[:, k], rtol=1e-14, atol=1e-300,
                                   err_msg=name)
    assert np.max(np.abs(result["p02_eta3"])) > 0.01, "the bridge should move"
    with pytest.raises(ValueError, match="one pontoon"):
        fb.simulate(BRIDGE_CASE, duration=1, cells=True)


def test_simulate_overrides_and_seed(grid_case):
    a = fb.simulate(grid_case, duration=2, seed=4)
    b = fb.simulate(grid_case, duration=2, seed=4, overrides={"model.alpha": 1.1})
    c = fb.simulate(grid_case, duration=2, seed=5)
    np.testing.assert_array_equal(a["eta3"], b["eta3"])
    assert not np.array_equal(a["zeta"], c["zeta"])


def test_harmonic_equals_freeboard_harmonic_json(cli, tmp_path):
    T, V, M = 8.0, 0.9, 2.0e6
    t = np.arange(0, 6 * T, 0.05)
    w = 2 * np.pi / T
    f = 3.0e5 * np.cos(w * t - 0.3) + 2.0e4 * np.cos(3 * w * t) + 1.0e3
    force = tmp_path / "force.csv"
    with open(force, "w") as out:
        out.write("t,Fx\n")
        for a, b in zip(t, f):
            out.write(f"{a!r},{b!r}\n")
    text = cli("harmonic", "--force", force, "--period", T, "--velocity", V,
               "--displaced-mass", M, "--ramp", T, "--json")
    expected = json.loads(text)
    tt, ff = fb.read_force(force)
    np.testing.assert_array_equal(tt, t)
    ls, rep = fb.harmonic_fit(tt, ff, period=T, velocity=V, displaced_mass=M, ramp=T)
    for ours, theirs in ((ls, expected["least_squares"]), (rep, expected["report_method"])):
        assert math.isclose(math.degrees(ours["phase"]), theirs["phase_deg"], rel_tol=1e-12)
        for key in ("amplitude", "inertia_amplitude", "viscous_amplitude", "residual_rms",
                    "added_mass", "damping", "mean", "omega", "velocity", "t_start", "t_stop"):
            assert math.isclose(ours[key], theirs[key], rel_tol=1e-12, abs_tol=1e-9), key
        assert ours["periods_used"] == theirs["periods_used"]
        assert ours["samples"] == theirs["samples"]
        # The CLI's key and type (issue 20 item 15): the phase in degrees, counts as ints.
        assert math.isclose(ours["phase_deg"], theirs["phase_deg"], rel_tol=1e-12)
        for key in ("periods_used", "samples", "harmonics"):
            assert isinstance(ours[key], int), key
    assert math.isclose(ls["added_mass_se"], expected["least_squares"]["added_mass_se"],
                        rel_tol=1e-10)


def test_version_attribute(cli):
    """``freeboard.__version__`` is the library's version, as ``freeboard --version`` prints."""
    assert fb.__version__ == fb.version()
    assert cli("--version").strip() == f"freeboard {fb.__version__}"


# ---- errors -----------------------------------------------------------------------------


def test_errors_carry_the_library_message(tmp_path):
    with pytest.raises(fb.FreeboardIOError) as err:
        fb.Case(tmp_path / "missing.yml")
    assert "missing.yml" in str(err.value) and err.value.status_name == "FB_ERR_IO"
    with pytest.raises(OSError):
        fb.simulate(tmp_path / "missing.yml")

    bad = tmp_path / "bad.yml"
    bad.write_text("pontoon:\n  lenght: 40\n")
    with pytest.raises(fb.FreeboardValueError) as err:
        fb.Deck.from_case(bad)
    assert "bad.yml:2:" in str(err.value) and "length" in str(err.value)

    with pytest.raises(fb.FreeboardValueError, match="beam"):
        fb.Deck(shape="circtangle", length=10.0, beam=20.0)
    with pytest.raises(TypeError, match="unknown deck value 'lenght'"):
        fb.Deck(lenght=3)
    with pytest.raises(fb.FreeboardValueError, match="alpha"):
        fb.Case(None).set("model.alpha", -1)
    # The simulate overrides are read and checked by the case file's rules (fb_case_set).
    with pytest.raises(fb.FreeboardValueError,
                       match="simulation.dt: must be a positive number of seconds, got -1"):
        fb.Case(None)._override("simulation.dt", -1)
    with pytest.raises(fb.FreeboardValueError,
                       match="waves.seed: must be a whole number from 0 to 2147483647, got 2.5"):
        fb.Case(None)._override("waves.seed", 2.5)
    with pytest.raises(fb.FreeboardValueError, match="unknown setting 'model.alpha'"):
        fb.Case(None)._override("model.alpha", 1)


def test_bad_arguments_raise_clearly():
    deck = fb.Deck.from_case(None)
    n = deck.count
    with pytest.raises(ValueError, match=r"zeta must have shape \(10,\)"):
        deck.loads(np.zeros(n + 1), [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"eta must have shape \(3,\)"):
        deck.loads(np.zeros(n), [0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"acc must have shape \(4, 3\)"):
        deck.loads(np.zeros((4, n)), np.zeros((4, 3)), np.zeros((3, 3)))
    zeta = np.zeros((5, n))
    zeta[3, 7] = np.nan
    with pytest.raises(ValueError, match="row 3: the elevation at cell 7 is not finite"):
        deck.loads(zeta, np.zeros((5, 3)), np.zeros((5, 3)))
    with pytest.raises(ValueError, match="row 0: the roll acceleration is not finite"):
        deck.loads(np.zeros(n), [0, 0, 0], [0, np.inf, 0])
    with pytest.raises(TypeError, match="zeta must be an array of numbers"):
        deck.loads(["a"] * n, [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="frame must be one of"):
        fb.read_motions("x.csv", n, "long-y")
    with pytest.raises(ValueError, match="t and f must have the same length"):
        fb.harmonic_fit([0, 1, 2], [0, 1], period=1, velocity=1)
    with pytest.raises(fb.FreeboardValueError, match="whole periods"):
        fb.harmonic_fit(np.arange(10.0), np.zeros(10), period=8, velocity=1)
    deck.close()
    with pytest.raises(ValueError, match="closed"):
        deck.cells


def test_closed_waves_are_never_read(grid_case):
    # A field reads its waves' components at every call: once they are closed, it raises
    # (it used to read freed memory: a segfault in elevation(), "out of memory" in record()).
    waves = fb.Waves(grid_case, duration=30)
    field = waves.field([0, 5], [0, -12], step=True)
    before = field.elevation(2.0)
    assert np.all(np.isfinite(before))
    waves.close()
    with pytest.raises(ValueError, match="waves have been closed"):
        field.elevation(2.0)
    with pytest.raises(ValueError, match="waves have been closed"):
        field.record(0.1, 10)
    field.close()
    with pytest.raises(ValueError, match="closed"):
        waves.field([0], [0])


def test_huge_finite_inputs_give_an_error_not_inf():
    # Finite inputs whose loads overflow raise with the row (they returned -inf and nan).
    deck = fb.Deck.from_case(None)
    zeta = np.zeros((2, deck.count))
    with pytest.raises(fb.FreeboardError, match="row 1: the deck loads are not finite"):
        deck.loads(zeta, [[0, 0, 0], [1e300, 1e300, 0]], np.zeros((2, 3)))
    deck.close()


def test_none_paths_raise_type_error():
    # None where a file is required is a TypeError, not a NULL path into the library (an
    # assertion in a debug build).
    deck = fb.Deck.from_case(None)
    with pytest.raises(TypeError, match="motions path must be a path"):
        deck.loads_file(None)
    with pytest.raises(TypeError, match="force path must be a path"):
        fb.read_force(None)
    with pytest.raises(TypeError, match="motions path must be a path"):
        fb.read_motions(None, deck.count)
    deck.close()


def rss_kib():
    """Resident set size of this process [KiB] (Linux)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (os.sysconf("SC_PAGE_SIZE") // 1024)


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc")
def test_ten_thousand_calls_keep_memory_flat(tmp_path):
    deck = fb.Deck.from_case(None)
    zeta = np.full(deck.count, 2.4)
    bad = zeta.copy()
    bad[2] = np.nan
    missing = tmp_path / "missing.yml"

    def calls(count):
        for _ in range(count):
            deck.loads(zeta, [0.1, 0.01, 0.0], [0.2, 0.0, 0.0])
            with pytest.raises(ValueError):
                deck.loads(bad, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
            with pytest.raises(OSError):
                fb.Case(missing)
            fb.Deck(ny=12).close()

    calls(1000)  # warm up: caches, the allocator's pools
    before = rss_kib()
    calls(10000)
    grown = rss_kib() - before
    print(f"RSS growth over 10,000 rounds of 4 calls: {grown} KiB")
    assert grown < 1024, f"RSS grew by {grown} KiB over 10,000 calls"
