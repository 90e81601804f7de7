# Tests of the survey-program, compare, Allan and datasheet entry points of the Python module
# `eou` (python/eou_module.cpp), run by ctest as python.pytest. Reference: the `eou` CLI on the
# same inputs (eou run --program, eou compare, eou allan, eou model from-datasheet). The CLI
# prints exactly rounded numbers with a fixed count of significant digits (10 for run/compare,
# 6 for allan; src/eou/io/table.cpp), so a module value formatted with that count must give the
# printed number: equality to the last printed digit.
import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import eou

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODEL = str(ROOT / "models" / "iscwsa-mwd-rev5.yaml")
SURVEY = str(ROOT / "surveys" / "iscwsa-1.csv")
PROGRAM = str(ROOT / "tests" / "data" / "program" / "a12.program.yaml")
GYRO = str(ROOT / "models" / "owsg-gyro-ns.yaml")


def eou_binary():
    return os.environ.get("EOU_BINARY") or str(ROOT / "build" / "eou")


def cli(*args, ok=(0,)):
    # `eou compare` exits 1 when a row fails its tolerances (docs/cli.md); other codes are errors.
    p = subprocess.run([eou_binary(), *args], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode in ok, p.stderr
    out = p.stdout
    return list(csv.DictReader(line for line in out.splitlines() if not line.startswith("#")))


def same_printed(value, printed, digits=10):
    return float("%.*g" % (digits, value)) == float(printed)


COV = {"nn": (0, 0), "ee": (1, 1), "vv": (2, 2), "ne": (0, 1), "nv": (0, 2), "ev": (1, 2)}


# ---- survey programs ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def a12():
    p = eou.read_program(PROGRAM)
    s = eou.read_survey(p.survey)
    return p, s, eou.run(p, s)


def test_read_program_attributes(a12):
    p, s, _ = a12
    assert p.name == "Well A-12 plan" and len(p) == 3
    assert [to for _, to, _ in p.legs] == [900.0, 2800.0, None]
    assert [name for _, _, name in p.legs] == ["gyro top hole", "", "MWD run 2"]
    assert p.legs[0][0].short_name == "GYRO-NS" and p.legs[1][0].id == "ISCWSA-MWD-REV5.11"
    assert pathlib.Path(p.survey).resolve() == pathlib.Path(SURVEY).resolve()


def test_program_equals_cli_to_last_printed_digit(a12):
    _, _, r = a12
    rows = cli("run", "--program", PROGRAM)
    assert len(rows) == len(r) == 268
    for name in ("md", "north", "east", "tvd", "horiz_major", "horiz_minor", "horiz_major_azi"):
        bad = [k for k, row in enumerate(rows) if not same_printed(getattr(r, name)[k], row[name])]
        assert not bad, (name, bad[:3])
    for c, (i, j) in COV.items():
        bad = [k for k, row in enumerate(rows) if not same_printed(r.cov[k, i, j], row["cov_" + c])]
        assert not bad, (c, bad[:3])
    assert r.leg.dtype == np.int64
    assert [int(x) for x in r.leg] == [int(row["leg"]) for row in rows]
    assert set(r.leg.tolist()) == {1, 2, 3}


def test_program_per_term_equals_cli(a12):
    p, s, _ = a12
    r = eou.run(p, s, per_term=True)
    assert list(r.per_term) == r.terms
    # W and G terms once per well (CODE), R and S once per leg (CODE@legN).
    assert "DRFR@leg1" in r.terms and "DRFR@leg3" in r.terms and "DRFR" not in r.terms
    assert any("@" not in t for t in r.terms)
    index = {float(x): k for k, x in enumerate(r.md)}
    checked = 0
    for row in cli("run", "--program", PROGRAM, "--per-term"):
        k = index[float(row["md"])]
        if row["term"] == "TOTAL":
            cov = r.cov[k]
        else:
            key = row["term"] if row["leg"] == "well" else f"{row['term']}@leg{row['leg']}"
            cov = r.per_term[key][k]
        for c, (i, j) in COV.items():
            assert same_printed(cov[i, j], row["cov_" + c]), (row["md"], row["term"], c)
        checked += 1
    assert checked == 268 * (len(r.terms) + 1)


def test_program_built_in_python_equals_file(a12):
    p, s, r = a12
    gyro, mwd = eou.load_model(GYRO), eou.load_model(MODEL)
    q = eou.Program([(gyro, 900), (mwd, 2800), (mwd, None, "MWD run 2")], name="A-12")
    assert q.name == "A-12" and len(q) == 3
    r2 = eou.run(q, s)
    np.testing.assert_array_equal(r2.cov, r.cov)
    np.testing.assert_array_equal(r2.leg, r.leg)


def test_program_to_md_in_survey_depth_unit(a12):
    # The same well in feet: to_md in ft, converted with the survey's depth unit.
    p, s, r = a12
    gyro, mwd = eou.load_model(GYRO), eou.load_model(MODEL)
    ft = eou.Survey(s.md / 0.3048, s.inc, s.azi, depth_unit="ft", latitude=60, gravity=9.80665,
                    btotal=50000, dip=72, declination=-4, convergence=0, tvd=s.tvd / 0.3048)
    q = eou.Program([(gyro, 900 / 0.3048), (mwd, 2800 / 0.3048), (mwd, None)])
    r2 = eou.run(q, ft)
    np.testing.assert_array_equal(r2.leg, r.leg)
    scale = np.abs(r.cov).max()
    np.testing.assert_allclose(r2.cov, r.cov, rtol=1e-10, atol=1e-12 * scale)


def test_one_leg_program_equals_model(a12):
    _, s, _ = a12
    m = eou.load_model(MODEL)
    r1 = eou.run(m, s, per_term=True)
    r2 = eou.run(eou.Program([(m, None)]), s, per_term=True)
    assert r1.leg is None and r2.leg.tolist() == [1] * len(s)
    assert r2.terms == r1.terms
    np.testing.assert_array_equal(r2.cov, r1.cov)


def test_tie_on_cov_is_added_to_every_station(a12):
    _, s, _ = a12
    m = eou.load_model(MODEL)
    c = np.array([[4.0, 1.0, 0.0], [1.0, 9.0, 0.5], [0.0, 0.5, 1.0]])
    r0 = eou.run(eou.Program([(m, None)]), s)
    r1 = eou.run(eou.Program([(m, None)], tie_on_cov=c), s)
    np.testing.assert_allclose(r1.cov - r0.cov, np.broadcast_to(c, r0.cov.shape), rtol=0,
                               atol=1e-9)


def test_program_legs_out_of_order_rejected():
    m = eou.load_model(MODEL)
    with pytest.raises(eou.InputError) as e:
        eou.Program([(m, 1000), (m, 900), (m, None)])
    assert "leg 2 ends at MD 900" in str(e.value)
    with pytest.raises(eou.InputError):
        eou.Program([(m, None), (m, 900)])


def test_program_file_error_carries_file_line_column():
    bad = str(ROOT / "tests" / "data" / "program" / "bad-key.program.yaml")
    with pytest.raises(eou.InputError) as e:
        eou.read_program(bad)
    assert (e.value.line, e.value.column) == (3, 63)
    assert "unknown key 'legs[0].colour'" in str(e.value)


def test_station_below_last_leg_is_input_error(a12):
    _, s, _ = a12
    with pytest.raises(eou.InputError) as e:
        eou.run(eou.Program([(eou.load_model(MODEL), 1000)]), s)
    assert "below the last leg" in str(e.value)


# ---- compare ------------------------------------------------------------------------------

def rows_of(x):
    return x.to_dict("records") if hasattr(x, "to_dict") else x


def test_compare_equals_cli(a12):
    p, s, _ = a12
    m = eou.load_model(MODEL)
    got = rows_of(eou.compare([p, m], [s], ["h=1%"], budget=True, policy="capability"))
    want = cli("compare", "--program", PROGRAM, "--model", MODEL, "--survey", SURVEY,
               "--tolerance", "h=1%", "--budget", "--policy", "capability", ok=(0, 1))
    assert len(got) == len(want) == 2
    for g, w in zip(got, want):
        assert g["model"] == w["model"]
        assert g["verdict"] == w["verdict"] and g["policy"] == w["policy"] == "capability"
        for k in ("td", "n", "e", "tvd", "horiz_major", "worst_utilisation"):
            assert same_printed(g[k], w[k]), (k, g[k], w[k])
        assert g["worst_tolerance"] == w["worst_tolerance"]
        if w["first_exceeded_md"]:
            assert same_printed(g["first_exceeded_md"], w["first_exceeded_md"])
        else:
            assert g["first_exceeded_md"] is None
        for i, (term, share) in enumerate(g["budget"]):
            assert term == w[f"term_{i + 1}"] and same_printed(share, w[f"share_{i + 1}"])
    assert got[0]["model"] == "Well A-12 plan" or got[1]["model"] == "Well A-12 plan"
    assert any(t.endswith("@leg3") for r in got for t, _ in r["budget"])


def test_compare_as_built_default_equals_cli(a12):
    _, s, _ = a12
    got = rows_of(eou.compare([eou.load_model(MODEL)], [s], ["h=1:75", "tvd=20m"],
                              metric="axis", sigma=3))
    want = cli("compare", "--model", MODEL, "--survey", SURVEY, "--tolerance", "h=1:75",
               "--tolerance", "tvd=20m", "--metric", "axis", "--sigma", "3", ok=(0, 1))
    assert len(got) == len(want) == 1
    g, w = got[0], want[0]
    assert g["policy"] == w["policy"] == "as-built" and g["verdict"] == w["verdict"]
    for k in ("n", "e", "tvd", "horiz_major", "worst_utilisation"):
        assert same_printed(g[k], w[k]), k


def test_compare_bad_tolerance_is_error(a12):
    _, s, _ = a12
    with pytest.raises(eou.Error):
        eou.compare([eou.load_model(MODEL)], [s], ["x=1%"])
    with pytest.raises(eou.Error):
        eou.compare([eou.load_model(MODEL)], [s], ["h=1%"], policy="maybe")


# ---- allan --------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def gyro_log(tmp_path_factory):
    # White rate noise plus a random walk, 4000 samples at 10 Hz (seeded: reproducible).
    rng = np.random.default_rng(19)
    rate = 10.0
    x = 0.05 * rng.standard_normal(4000) + np.cumsum(1e-4 * rng.standard_normal(4000))
    p = tmp_path_factory.mktemp("allan") / "gyro.csv"
    with open(p, "w") as f:
        f.write("time_s,gx_dps\n")
        for k, v in enumerate(x):
            f.write("%.1f,%.17g\n" % (k / rate, v))
    return str(p), x, rate


def check_allan(got, rows):
    assert len(got["tau"]) == len(rows)
    for k, row in enumerate(rows):
        assert int(row["m"]) == got["m"][k] and int(row["terms"]) == got["terms"][k]
        assert int(row["alpha"]) == got["alpha"][k]
        for key, col in (("tau", "tau_s"), ("deviation", "deviation"), ("edf", "edf"),
                         ("ci_lo", "ci_lo"), ("ci_hi", "ci_hi"), ("v30_lo", "v30_lo"),
                         ("v30_hi", "v30_hi")):
            if row[col] == "":
                assert np.isnan(got[key][k]), (key, k)
            else:
                assert same_printed(got[key][k], row[col], 6), (key, k, got[key][k], row[col])


@pytest.mark.parametrize("kind", ["oadev", "adev", "mdev"])
def test_allan_equals_cli(gyro_log, kind):
    path, x, rate = gyro_log
    got = eou.allan(x, rate, type=kind)
    check_allan(got, cli("allan", "-i", path, "-t", kind))
    assert got["m"][0] == 1 and got["tau"][0] == pytest.approx(0.1)


def test_allan_given_factors_equal_cli(gyro_log):
    path, x, rate = gyro_log
    got = eou.allan(x, rate, type="adev", taus=np.array([1, 3, 10, 30]), alpha=0)
    check_allan(got, cli("allan", "-i", path, "-t", "adev", "--taus", "1,3,10,30", "--alpha", "0"))
    assert got["m"].tolist() == [1, 3, 10, 30]


def test_allan_bad_input():
    with pytest.raises(eou.InputError) as e:
        eou.allan([1.0, 2.0, float("nan"), 3.0, 4.0, 5.0], 10.0)
    assert e.value.station == 2
    with pytest.raises(eou.Error):
        eou.allan(np.zeros(100), 10.0, taus=[1000])
    with pytest.raises(eou.Error):
        eou.allan(np.zeros(100), 10.0, type="hdev")


# ---- model from datasheet -----------------------------------------------------------------

@pytest.mark.parametrize("sheet", ["tests/cli/models/datasheet-consumer-mems.yaml",
                                   "models/datasheets/stim300.yaml",
                                   "models/datasheets/rst-inclinometer-probe.yaml"])
def test_model_from_datasheet_equals_cli(tmp_path, sheet):
    src = str(ROOT / sheet)
    out = tmp_path / "model.yaml"
    p = subprocess.run([eou_binary(), "model", "from-datasheet", src, "--output", str(out)],
                       check=True, capture_output=True, text=True, cwd=ROOT)
    want = eou.load_model(str(out))
    got = eou.model_from_datasheet(src)
    assert got.hash == want.hash and got.terms == want.terms and got.id == want.id
    # The CLI's warnings (stderr) are the model's warnings here.
    cli_warnings = [l for l in p.stderr.splitlines() if l.startswith("eou: warning: ")]
    assert len(got.warnings) == len(cli_warnings)
    for w in got.warnings:
        assert any(w in l for l in cli_warnings), w


def test_model_from_datasheet_runs_like_its_written_model(tmp_path):
    src = str(ROOT / "models" / "datasheets" / "stim300.yaml")
    out = tmp_path / "model.yaml"
    subprocess.run([eou_binary(), "model", "from-datasheet", src, "--output", str(out)],
                   check=True, capture_output=True, cwd=ROOT)
    s = eou.read_survey(SURVEY)
    np.testing.assert_array_equal(eou.run(eou.model_from_datasheet(src), s).cov,
                                  eou.run(eou.load_model(str(out)), s).cov)


def test_model_from_datasheet_error_carries_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("datasheet_format: 1\nnot_a_key: 3\n")
    with pytest.raises(eou.InputError) as e:
        eou.model_from_datasheet(str(p))
    assert e.value.file == str(p) and e.value.line > 0


def test_model_from_datasheet_rejects_like_cli():
    # The CLI rejects this datasheet at tests/cli/models/datasheet-rate-random-walk.yaml:7:21.
    src = str(ROOT / "tests" / "cli" / "models" / "datasheet-rate-random-walk.yaml")
    with pytest.raises(eou.InputError) as e:
        eou.model_from_datasheet(src)
    assert (e.value.file, e.value.line, e.value.column) == (src, 7, 21)
    assert "gyro.rate_random_walk: not modelled" in str(e.value)


# ---- ekf ----------------------------------------------------------------------------------

EKF_SCENARIO = str(ROOT / "tests" / "data" / "ekf" / "good_minimal.yaml")


@pytest.mark.parametrize("schedule,fusion,runs,seed", [("continuous", "naive", 5, 3),
                                                       ("chain:2,burst:20s/10s", "both", 3, 1),
                                                       ("single:0.2Hz", "naive", 4, 7)])
def test_ekf_equals_cli(schedule, fusion, runs, seed):
    got = rows_of(eou.ekf(EKF_SCENARIO, schedule=schedule, fusion=fusion, runs=runs, seed=seed))
    want = cli("ekf", "--scenario", EKF_SCENARIO, "--schedule", schedule, "--fusion", fusion,
               "--runs", str(runs), "--seed", str(seed))
    assert len(got) == len(want) > 0
    for g, w in zip(got, want):
        assert list(g) == list(w)
        for k, printed in w.items():
            if k in ("schedule", "fusion"):
                assert g[k] == printed
            elif printed == "":
                assert np.isnan(g[k]), k
            else:
                assert same_printed(g[k], printed, 6), (k, g[k], printed)


def test_ekf_errors():
    bad = str(ROOT / "tests" / "data" / "ekf" / "unknown_key.yaml")
    with pytest.raises(eou.InputError) as e:
        eou.ekf(bad)
    assert (e.value.file, e.value.line, e.value.column) == (bad, 14, 3)
    with pytest.raises(eou.InputError):
        eou.ekf(EKF_SCENARIO, runs=100000000)  # bounded before it runs, as --max-work
    with pytest.raises(eou.InputError):
        eou.ekf(EKF_SCENARIO, schedule="sometimes")


def test_program_example_script_runs():
    import sys
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in [os.path.dirname(eou.__file__),
                                                    env.get("PYTHONPATH", "")] if p)
    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "examples" / "program_compare.py")],
                         check=True, capture_output=True, text=True, cwd=ROOT, env=env).stdout
    assert "gyro then MWD: 268 stations, legs [1, 2]" in out
    assert "OADEV at tau = 0.01 s: 0.0100" in out


@pytest.mark.parametrize("spec", ["td", "every:10", "every:300m", "md:600,1500,8000"])
def test_run_stations_equals_cli(spec):
    # stations= selects the stations `eou run --stations` writes (MDs in metres).
    m = eou.load_model(MODEL)
    s = eou.read_survey(SURVEY)
    r = eou.run(m, s, stations=spec)
    rows = cli("run", "--model", MODEL, "--survey", SURVEY, "--stations", spec)
    assert len(r.md) == len(rows) > 0
    for k, row in enumerate(rows):
        assert same_printed(r.md[k], row["md"])
        assert same_printed(r.cov[k, 0, 0], row["cov_nn"])
        assert same_printed(r.horiz_major[k], row["horiz_major"])


def test_run_stations_rejects_an_md_without_a_station():
    m = eou.load_model(MODEL)
    s = eou.read_survey(SURVEY)
    with pytest.raises(eou.Error):
        eou.run(m, s, stations="md:601")
