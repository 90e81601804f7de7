# Tests of eou.clearance, sidetrack and leg-column programs and the pandas paths of the Python
# module `eou` (python/eou_module.cpp), run by ctest as python.pytest. Reference: the `eou` CLI
# on the same inputs (eou clearance, eou run --program [--per-term]): it prints exactly rounded
# numbers with 10 significant digits (src/eou/io/table.cpp), its "summary:" lines 6 (SF, hole
# radius) and 8 (MDs), so a module value formatted with that count must give the printed
# number: equality to the last printed digit. Clearance data: the ISCWSA standard clearance set,
# reference well and offsets 01-06 (tests/data/clearance/README.md).
import csv
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import eou

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLEAR = ROOT / "tests" / "data" / "clearance"
REF = str(CLEAR / "surveys" / "reference-well.csv")
OFFSETS = [str(CLEAR / "surveys" / f"0{i}-well.csv") for i in range(1, 7)]
CLEAR_MODEL = str(CLEAR / "iscwsa-mwd-rev4-clearance-set.yaml")
PROG = ROOT / "tests" / "data" / "program"
MODEL = str(ROOT / "models" / "iscwsa-mwd-rev5.yaml")
SURVEY = str(ROOT / "surveys" / "iscwsa-1.csv")

NUMERIC = ["ref_md", "ref_tvd", "ref_north", "ref_east", "offset_md", "offset_tvd",
           "offset_north", "offset_east", "horiz_bearing", "cc_distance", "ref_pcr",
           "offset_pcr", "calc_hole", "sf", "masd", "separation"]
COV = {"nn": (0, 0), "ee": (1, 1), "vv": (2, 2), "ne": (0, 1), "nv": (0, 2), "ev": (1, 2)}


def eou_binary():
    return os.environ.get("EOU_BINARY") or str(ROOT / "build" / "eou")


def cli_text(*args, ok=(0,)):
    p = subprocess.run([eou_binary(), *args], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode in ok, p.stderr
    return p.stdout


def table(text):
    return list(csv.DictReader(l for l in text.splitlines() if not l.startswith("#")))


def columns(text):
    return next(l for l in text.splitlines() if not l.startswith("#")).split(",")


def same_printed(value, printed, digits=10):
    return float("%.*g" % (digits, value)) == float(printed)


# ---- clearance ----------------------------------------------------------------------------

def cli_clearance(*extra, offsets=OFFSETS):
    args = ["clearance", "--reference", REF, "--model", CLEAR_MODEL, *extra]
    for o in offsets:
        args += ["--offset", o]
    return cli_text(*args, ok=(0, 1))  # exit 1: an SF below the stop threshold


SUMMARY = re.compile(r"# summary: (.*): min SF (\S+) at ref MD (\S+) m, offset MD (\S+) m: "
                     r"(\S+); hole radius (\S+) m")


def check_clearance(got, text):
    rows = table(text)
    assert got.columns == columns(text)
    assert len(got) == len(rows) > 0
    for name in NUMERIC:
        v = got[name]
        assert v.dtype == np.float64
        bad = [k for k, row in enumerate(rows) if not same_printed(v[k], row[name])]
        assert not bad, (name, bad[:3], v[bad[0]], rows[bad[0]][name])
    assert got.offset.tolist() == [row["offset"] for row in rows]
    assert got.status.tolist() == [row["status"] for row in rows]
    summaries = [SUMMARY.match(l) for l in text.splitlines() if l.startswith("# summary:")]
    assert len(summaries) == len(got.summaries)
    for m, s in zip(summaries, got.summaries):
        assert m, "summary line not understood"
        assert s["offset"] == m.group(1)
        assert same_printed(s["min_sf"], m.group(2), 6)
        assert same_printed(s["ref_md"], m.group(3), 8)
        assert same_printed(s["offset_md"], m.group(4), 8)
        assert s["status"] == m.group(5)
        assert same_printed(s["hole_radius"], m.group(6), 6)


@pytest.fixture(scope="module")
def iscwsa_set():
    return eou.clearance(REF, OFFSETS, eou.load_model(CLEAR_MODEL))


def test_clearance_iscwsa_set_equals_cli(iscwsa_set):
    check_clearance(iscwsa_set, cli_clearance())
    assert iscwsa_set.offsets == OFFSETS
    assert set(iscwsa_set.offset.tolist()) == set(OFFSETS)
    p = iscwsa_set.parameters
    assert (p["k"], p["sigma_pa"], p["surface_margin"], p["scan"]) == (3.5, 0.5, 0.3, "3d")
    assert p["policy"] == {"stop": 1.0, "caution": 1.5}
    # The hole sizes of the set (36 in reference, 24 in offsets; acr_setup.json).
    assert p["reference_hole_radius"] == pytest.approx(18 * 0.0254, abs=1e-15)
    assert all(s["diameter_source"] == "metadata" for s in iscwsa_set.summaries)
    np.testing.assert_allclose(iscwsa_set.calc_hole, 30 * 0.0254, rtol=1e-15)


@pytest.mark.parametrize("kwargs,flags", [
    (dict(scan="horizontal", correlated=True), ["--scan", "horizontal", "--correlated"]),
    (dict(scan="normal-plane", k=2.0, sigma_pa=0.2, surface_margin=0.0),
     ["--scan", "normal-plane", "--k", "2", "--sigma-pa", "0.2", "--surface-margin", "0"]),
    (dict(step=15.0, reference_diameter="17.5in", offset_diameter="311mm"),
     ["--step", "15", "--reference-diameter", "17.5in", "--offset-diameter", "311mm"]),
    (dict(sf_cutoff=5.0), ["--sf-cutoff", "5"]),
])
def test_clearance_options_equal_cli(kwargs, flags):
    offs = OFFSETS[:3]
    got = eou.clearance(REF, offs, eou.load_model(CLEAR_MODEL), **kwargs)
    check_clearance(got, cli_clearance(*flags, offsets=offs))


def test_clearance_surveys_and_separate_models_equal_paths(iscwsa_set):
    m = eou.load_model(CLEAR_MODEL)
    got = eou.clearance(eou.read_survey(REF), [eou.read_survey(o) for o in OFFSETS],
                        reference_model=m, offset_model=m)
    for name in NUMERIC:
        np.testing.assert_array_equal(got[name], iscwsa_set[name])
    assert got.offsets == [eou.read_survey(o).source for o in OFFSETS]


def test_clearance_policy_dict_and_file(tmp_path):
    m = eou.load_model(CLEAR_MODEL)
    pol = tmp_path / "policy.txt"
    pol.write_text("stop: 1.2\nalert: 2.5\n")
    text = cli_clearance("--policy", str(pol), offsets=OFFSETS[3:5])
    for policy in ({"alert": 2.5, "stop": 1.2}, str(pol), pol):
        got = eou.clearance(REF, OFFSETS[3:5], m, policy=policy)
        check_clearance(got, text)
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, OFFSETS[:1], m, policy={"caution": 1.5})
    assert "no 'stop' threshold" in str(e.value)


def test_clearance_errors(tmp_path):
    m = eou.load_model(CLEAR_MODEL)
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, OFFSETS[:1])
    assert "no error model" in str(e.value)
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, OFFSETS[:1], m, reference_diameter="8.5")
    assert e.value.file == "reference_diameter" and "is not a diameter" in str(e.value)
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, OFFSETS[:1], m, offset_diameter="11m")
    assert e.value.file == "offset_diameter" and "outside the accepted range" in str(e.value)
    with pytest.raises(eou.InputError):
        eou.clearance(REF, OFFSETS[:1], m, scan="sideways")
    with pytest.raises(eou.InputError):
        eou.clearance(REF, OFFSETS[:1], m, k=0)
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, [REF], m)
    assert "identical to the reference" in str(e.value) and e.value.file == REF
    noslot = tmp_path / "noslot.csv"
    noslot.write_text("\n".join(l for l in open(OFFSETS[0]).read().splitlines()
                                if not l.startswith("# slot_")) + "\n")
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, [str(noslot)], m)
    assert e.value.file == str(noslot) and e.value.field == "slot_north_m"
    bad = tmp_path / "bad.csv"
    bad.write_text("md,inc,azi\n0,0,0\n10,200,0\n")
    with pytest.raises(eou.InputError) as e:
        eou.clearance(REF, [str(bad)], m)
    assert (e.value.file, e.value.line) == (str(bad), 3)


def test_clearance_releases_the_gil(iscwsa_set):
    # Two Python threads evaluate the set at once; each equals the single-threaded result.
    import threading
    m = eou.load_model(CLEAR_MODEL)
    out = [None, None]

    def work(i):
        out[i] = eou.clearance(REF, OFFSETS, m)

    ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for r in out:
        np.testing.assert_array_equal(r.sf, iscwsa_set.sf)


def test_clearance_to_pandas(iscwsa_set):
    pd = pytest.importorskip("pandas")
    df = iscwsa_set.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == iscwsa_set.columns
    assert len(df) == len(iscwsa_set)
    for name in NUMERIC:
        assert df[name].dtype == np.float64
        np.testing.assert_array_equal(df[name].to_numpy(), iscwsa_set[name])
    assert df["offset"].tolist() == iscwsa_set.offset.tolist()
    assert df.attrs["units"]["cc_distance"] == "m" and df.attrs["units"]["sf"] == ""
    assert df.attrs["units"]["horiz_bearing"] == "deg"
    s = iscwsa_set.to_pandas(summary=True)
    assert len(s) == 6 and s["offset"].tolist() == OFFSETS
    np.testing.assert_array_equal(s["min_sf"].to_numpy(),
                                  [x["min_sf"] for x in iscwsa_set.summaries])
    # The minimum SF of each offset is the minimum of its rows.
    for o, g in df.groupby("offset"):
        assert g["sf"].min() == s.set_index("offset").loc[o, "min_sf"]


def test_clearance_example_script_runs():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in [os.path.dirname(eou.__file__),
                                                    env.get("PYTHONPATH", "")] if p)
    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "examples" / "clearance.py")],
                         check=True, capture_output=True, text=True, cwd=ROOT, env=env).stdout
    assert "6 offsets" in out and "minimum SF" in out


# ---- sidetrack and leg-column programs ----------------------------------------------------

def check_run(r, text, program=True):
    rows = table(text)
    assert len(r) == len(rows) > 0
    for name in ("md", "inc", "azi", "north", "east", "tvd", "horiz_major", "horiz_minor",
                 "horiz_major_azi"):
        bad = [k for k, row in enumerate(rows) if not same_printed(getattr(r, name)[k], row[name])]
        assert not bad, (name, bad[:3])
    for c, (i, j) in COV.items():
        bad = [k for k, row in enumerate(rows) if not same_printed(r.cov[k, i, j], row["cov_" + c])]
        assert not bad, (c, bad[:3])
    if program:
        assert r.leg.tolist() == [int(row["leg"]) for row in rows]


def test_sidetrack_program_equals_cli():
    path = str(PROG / "a12-st1.program.yaml")
    p = eou.read_program(path)
    assert p.name == "Well A-12 ST1" and p.kop_md == 2025.0 and not p.by_column
    assert p.parent.name == "Well A-12 plan" and p.parent.parent is None and len(p.parent) == 3
    r = eou.run(p, eou.read_survey(p.survey))
    check_run(r, cli_text("run", "--program", path))
    # Parent stations above the KOP, then the sidetrack's own: the parent's legs cut at the KOP
    # (gyro to 900 m, MWD to 2025 m; its third leg starts below), then the sidetrack's MWD leg.
    assert sorted(set(r.leg.tolist())) == [1, 2, 3] and np.all(np.diff(r.leg) >= 0)
    assert r.md[r.leg == 2].max() == 2025.0 and r.md[r.leg == 3].min() > 2025.0


def test_sidetrack_per_term_equals_cli():
    path = str(PROG / "a12-st1.program.yaml")
    p = eou.read_program(path)
    r = eou.run(p, eou.read_survey(p.survey), per_term=True)
    index = {float(x): k for k, x in enumerate(r.md)}
    n = 0
    for row in table(cli_text("run", "--program", path, "--per-term")):
        k = index[float(row["md"])]
        if row["term"] == "TOTAL":
            cov = r.cov[k]
        else:
            key = row["term"] if row["leg"] == "well" else f"{row['term']}@leg{row['leg']}"
            cov = r.per_term[key][k]
        for c, (i, j) in COV.items():
            assert same_printed(cov[i, j], row["cov_" + c]), (row["md"], row["term"], c)
        n += 1
    assert n == len(r) * (len(r.terms) + 1)


def test_sidetrack_cycle_is_input_error():
    with pytest.raises(eou.InputError) as e:
        eou.read_program(str(PROG / "loop-a.program.yaml"))
    assert e.value.file.endswith("loop-b.program.yaml") and (e.value.line, e.value.column) == (3, 9)
    assert "cycle of parents" in str(e.value)


def test_leg_column_program_equals_cli_and_to_md_program():
    path = str(PROG / "a12-by-column.program.yaml")
    p = eou.read_program(path)
    assert p.by_column and [to for _, to, _ in p.legs] == [None, None, None]
    assert [name for _, _, name in p.legs] == ["gyro", "mwd1", "mwd2"]
    s = eou.read_survey(p.survey)
    r = eou.run(p, s)
    check_run(r, cli_text("run", "--program", path))
    # The leg column places the legs where a12.program.yaml's to_md puts them.
    q = eou.read_program(str(PROG / "a12.program.yaml"))
    r2 = eou.run(q, eou.read_survey(q.survey))
    np.testing.assert_array_equal(r.leg, r2.leg)
    np.testing.assert_array_equal(r.cov, r2.cov)


def test_leg_column_program_needs_a_leg_column():
    p = eou.read_program(str(PROG / "a12-by-column.program.yaml"))
    with pytest.raises(eou.Error) as e:
        eou.run(p, eou.read_survey(SURVEY))
    assert "has no leg column" in str(e.value)
    with pytest.raises(eou.Error):
        eou.compare([p], [eou.read_survey(p.survey)], ["h=1%"])


# ---- pandas -------------------------------------------------------------------------------

def test_run_to_pandas_has_the_cli_columns_and_units():
    pd = pytest.importorskip("pandas")
    r = eou.run(eou.load_model(MODEL), eou.read_survey(SURVEY), sigma=3.0)
    df = r.to_pandas()
    text = cli_text("run", "-m", MODEL, "-s", SURVEY, "--sigma", "3")
    assert list(df.columns) == [c for c in columns(text) if c != "flags"]
    assert all(df[c].dtype == np.float64 for c in df.columns)
    rows = table(text)
    for c in df.columns:
        bad = [k for k, row in enumerate(rows) if not same_printed(df[c].iloc[k], row[c])]
        assert not bad, (c, bad[:3])
    assert df.attrs["sigma"] == 3.0
    u = df.attrs["units"]
    assert (u["md"], u["cov_ne"], u["inc"], u["axis_2"], u["axis_2_azi"]) == ("m", "m2", "deg",
                                                                               "m", "deg")


def test_program_to_pandas_leg_and_per_term_frame():
    pytest.importorskip("pandas")
    path = str(PROG / "a12.program.yaml")
    p = eou.read_program(path)
    r = eou.run(p, eou.read_survey(p.survey), per_term=True)
    df = r.to_pandas()
    assert df.columns[-1] == "leg" and df["leg"].dtype == np.int64
    assert df["leg"].tolist() == r.leg.tolist()
    long = r.to_pandas(per_term=True)
    text = cli_text("run", "--program", path, "--per-term")
    assert list(long.columns) == columns(text)
    rows = table(text)
    assert len(long) == len(rows)
    assert long["term"].tolist() == [row["term"] for row in rows]
    assert long["leg"].tolist() == [row["leg"] for row in rows]
    for c in ("md", "cov_nn", "cov_ee", "cov_vv", "cov_ne", "cov_nv", "cov_ev"):
        assert long[c].dtype == np.float64
        bad = [k for k, row in enumerate(rows) if not same_printed(long[c].iloc[k], row[c])]
        assert not bad, (c, bad[:3])
    assert long.attrs["units"]["cov_nn"] == "m2"
    with pytest.raises(eou.Error):
        eou.run(p, eou.read_survey(p.survey)).to_pandas(per_term=True)


def test_single_model_per_term_frame_equals_cli():
    pytest.importorskip("pandas")
    r = eou.run(eou.load_model(MODEL), eou.read_survey(SURVEY), per_term=True,
                stations="every:50")
    long = r.to_pandas(per_term=True)
    text = cli_text("run", "-m", MODEL, "-s", SURVEY, "--per-term", "--stations", "every:50")
    assert list(long.columns) == columns(text)
    rows = table(text)
    assert long["term"].tolist() == [row["term"] for row in rows]
    for c in ("md", "cov_nn", "cov_ev"):
        assert all(same_printed(long[c].iloc[k], row[c]) for k, row in enumerate(rows)), c


def test_compare_and_ekf_frames():
    pd = pytest.importorskip("pandas")
    s = eou.read_survey(SURVEY)
    df = eou.compare([eou.load_model(MODEL)], [s], ["h=1%"])
    assert isinstance(df, pd.DataFrame) and len(df) == 1
    assert df["td"].dtype == np.float64 and df["verdict"].iloc[0] in ("PASS", "FAIL")


def test_without_pandas(monkeypatch):
    # sys.modules[name] = None makes `import name` raise ImportError: the module keeps working,
    # to_pandas says what is missing, compare returns plain rows.
    monkeypatch.setitem(sys.modules, "pandas", None)
    r = eou.run(eou.load_model(MODEL), eou.read_survey(SURVEY))
    with pytest.raises(ImportError) as e:
        r.to_pandas()
    assert "pandas" in str(e.value) and "python3-pandas" in str(e.value)
    c = eou.clearance(REF, OFFSETS[:1], eou.load_model(CLEAR_MODEL))
    with pytest.raises(ImportError):
        c.to_pandas()
    rows = eou.compare([eou.load_model(MODEL)], [eou.read_survey(SURVEY)], ["h=1%"])
    assert isinstance(rows, list) and isinstance(rows[0], dict)


# ---- a well and its sidetrack -------------------------------------------------------------

SIDE = CLEAR / "sidetrack"


@pytest.mark.parametrize("mode", ["deepest", "independent", "correlated"])
def test_sidetrack_clearance_equals_cli(mode):
    parent, st = str(SIDE / "parent.program.yaml"), str(SIDE / "st1.program.yaml")
    got = eou.clearance(eou.read_program(parent), eou.read_program(st),
                        correlated=mode == "correlated", independent=mode == "independent")
    flags = {"deepest": [], "independent": ["--independent"], "correlated": ["--correlated"]}[mode]
    text = cli_text("clearance", "--reference-program", parent, "--offset-program", st, *flags,
                    ok=(0, 1))
    check_clearance(got, text)
    assert got.offsets == [st]
    combination = got.parameters["sigma_combination"]
    assert combination == {"deepest": "deepest common point", "independent": "independent wells",
                           "correlated": "shared sources removed"}[mode]
    assert f"sigma combination: {combination}" in text  # the CLI's header names the same one


def test_sidetrack_clearance_errors():
    parent, st = eou.read_program(str(SIDE / "parent.program.yaml")), eou.read_program(
        str(SIDE / "st1.program.yaml"))
    with pytest.raises(eou.InputError) as e:
        eou.clearance(st, parent)  # reversed: the offset is not a sidetrack of the reference
    assert e.value.field == "parent"
    with pytest.raises(eou.InputError):
        eou.clearance(parent, st, scan="horizontal")
    with pytest.raises(eou.InputError):
        eou.clearance(parent, st, eou.load_model(MODEL))
    with pytest.raises(eou.InputError):
        eou.clearance(parent, REF)
    with pytest.raises(eou.InputError):
        eou.clearance(parent, st, correlated=True, independent=True)


def test_sidetrack_kop_outside_parent_is_input_error(tmp_path):
    text = open(PROG / "a12-st1.program.yaml").read().replace("kop_md: 2025", "kop_md: 99999")
    text = text.replace("parent: a12.program.yaml", f"parent: {PROG / 'a12.program.yaml'}")
    text = text.replace("survey: a12-st1.csv", f"survey: {PROG / 'a12-st1.csv'}")
    text = text.replace("../../../models/", f"{ROOT / 'models'}/")
    p = tmp_path / "far.program.yaml"
    p.write_text(text)
    prog = eou.read_program(str(p))
    with pytest.raises(eou.InputError) as e:
        eou.run(prog, eou.read_survey(prog.survey))
    assert e.value.file == str(p) and e.value.line > 0 and "outside the parent" in str(e.value)


def test_leg_column_with_a_single_model_is_named_in_warnings():
    s = eou.read_survey(str(PROG / "a12-legs.csv"))
    r = eou.run(eou.load_model(MODEL), s)
    assert any("the leg column names survey-program legs" in w for w in r.warnings)
    assert not any("leg column" in w for w in eou.run(eou.load_model(MODEL),
                                                      eou.read_survey(SURVEY)).warnings)
