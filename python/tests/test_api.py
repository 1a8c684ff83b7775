"""The API: run's sources and options, Result, Material, Path (equivalent to the path language), sweep
(equal to the CLI's SUMMARY.csv), compare (the CLI's verdict)."""
import csv
import pathlib

import numpy as np
import pytest

import mgdriver
from conftest import COPPER, SOURCE, run_cli


def test_sources_are_equivalent(copper_text):
    a = mgdriver.run(str(COPPER))
    b = mgdriver.run(COPPER)                 # os.PathLike
    c = mgdriver.run(copper_text)            # text
    for n in a.names:
        assert np.array_equal(a[n], b[n]) and np.array_equal(a[n], c[n])
    assert c.provenance["input_file"] == "<string>"


def test_options_match_the_cli(tmp_path):
    r = mgdriver.run(str(COPPER), integrator="cvode-adams", rtol=1e-7, columns=["sxx_MPa", "T_K"])
    assert r.names == ["t_s", "sxx_MPa", "T_K"] or r.names == ["sxx_MPa", "T_K"]
    cp = run_cli("run", COPPER, "-o", tmp_path / "a.csv", "--integrator", "cvode-adams", "--rtol", "1e-7",
                 "--columns", "sxx_MPa,T_K")
    assert cp.returncode == 0
    assert r.csv() == (tmp_path / "a.csv").read_text()
    assert r.stats["integrator"] == "cvode-adams"
    inc = mgdriver.run(str(COPPER), steps=500)
    assert inc.stats["integrator"] == "incremental" and inc.stats["steps"] >= 500
    cp = run_cli("run", COPPER, "-o", tmp_path / "i.csv", "--steps", "500")
    assert inc.csv() == (tmp_path / "i.csv").read_text()


def test_result_fields():
    r = mgdriver.run(str(COPPER))
    assert len(r) == 201 and r.ok
    assert r["F11"][0] == 1.0 and r["F11"][-1] == pytest.approx(0.9)
    assert r.columns["sxx_MPa"].flags["C_CONTIGUOUS"]
    assert r.final["F11"] == r["F11"][-1]
    st = r.stats
    assert st["steps"] > 0 and st["rhs_evals"] >= st["steps"] and st["integrator"] == "cvode-bdf"
    assert r.provenance["integrator"] == "cvode-bdf"
    with pytest.raises(KeyError, match="sxx_MPa"):
        r["sxx"]


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    df = mgdriver.run(str(COPPER)).to_pandas()
    assert list(df.columns)[0] == "t_s" and len(df) == 201


def test_material_set_and_get():
    cu = mgdriver.Material.from_file(COPPER)
    assert cu.id == "copper" and cu.type == "MGEOSMaterial"
    assert cu["S1"] == 1.5 and cu["hardening"] == "JohnsonCook"
    with pytest.raises(KeyError):
        cu["S2"]
    cu2 = cu.copy()
    cu2["S1"] = 1.45
    cu2["S2"] = 0.5
    assert cu2["S1"] == 1.45 and cu2["S2"] == 0.5 and cu["S1"] == 1.5
    assert "S1 1.45" in cu2.text and "S2 0.5" in cu2.text
    # the same numbers as the file with the line edited
    text = COPPER.read_text().replace("  S1 1.5", "  S1 1.45\n  S2 0.5")
    a = mgdriver.run(text)
    p = mgdriver.Path(cu2, temperature=298, thermal="adiabatic", output=201)
    p.ramp(1e-4, F11=0.9)
    b = mgdriver.run(p)
    assert a.csv() == b.csv()


def test_path_builder_is_the_path_language(tmp_path):
    """Every kind of line built in Python runs as the same text in a file does (CLI, bit for bit)."""
    cu = mgdriver.Material.from_file(COPPER)
    table = tmp_path / "hist.csv"
    table.write_text("t_s,F11\n0,1\n1e-6,0.999\n")
    p = mgdriver.Path(cu, temperature=300, output=41, rotation=(100.0, "z"))
    p.ramp(1e-6, F11=0.998, syy=0, szz=0, thermal="isothermal")
    p.reset(1e-8)
    p.table(table)
    p.hold(1e-6, thermal=("heating", 100.0))
    p.velgrad(1e-6, L12=100.0)
    with p.repeat(2):
        p.ramp(1e-6, F11=0.997, thermal=("temperature", 310))
        p.ramp(1e-6, F11=0.999)
    p.reset(1e-8)
    p.shock(up=300, rise=1e-9)
    text = p.text
    assert "Repeat 2" in text and "  End" in text and "thermal heating 100.0" in text
    f = tmp_path / "built.path"
    p.write(f)
    r = mgdriver.run(p)
    cp = run_cli("run", f, "-o", tmp_path / "built.csv")
    assert cp.returncode == 0, cp.stderr
    assert r.csv() == (tmp_path / "built.csv").read_text()
    # up = 300 m/s is below overdrive for this copper: an elastic precursor row and the plastic wave's
    assert "Us_m_s" in r.names and np.isfinite(r["Us_m_s"]).sum() == 2


def test_shipped_scene_rebuilt_in_python():
    cu = mgdriver.Material.from_file(COPPER)
    p = mgdriver.Path(cu, temperature=298, thermal="adiabatic", output=201).ramp(1e-4, F11=0.9)
    assert mgdriver.run(p).csv() == mgdriver.run(str(COPPER)).csv()


def test_sweep_equals_the_cli(tmp_path):
    params = {"S1": "1.4:1.6:3", "Ajc": [80.0, 100.0]}
    s = mgdriver.sweep(str(COPPER), params, jobs=2, keep_runs=True)
    cp = run_cli("sweep", COPPER, "--param", "S1=1.4:1.6:3", "--param", "Ajc=80,100", "--jobs", "2",
                 "-o", tmp_path / "sum.csv")
    assert cp.returncode == 0, cp.stderr
    with open(tmp_path / "sum.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert s.names == rows[0] and len(s) == 6 and s.failed == 0
    for j, n in enumerate(rows[0]):
        if n == "wall_s":
            continue
        got = s.columns[n]
        want = [r[j] for r in rows[1:]]
        if got.dtype.kind == "f":
            assert np.array_equal(got, np.array([float(w) if w else np.nan for w in want]), equal_nan=True), n
        else:
            assert [str(g) for g in got] == want, n
    assert s.values.shape == (6, 2) and s.values[1].tolist() == [1.4, 100.0]
    assert s.ok.all()
    # the kept runs are the members' runs
    cu = mgdriver.Material.from_file(COPPER)
    cu["S1"] = 1.5
    cu["Ajc"] = 100.0
    one = mgdriver.run(mgdriver.Path(cu, temperature=298, thermal="adiabatic", output=201).ramp(1e-4, F11=0.9))
    assert s.runs[3].csv() == one.csv()
    assert s.columns["sxx_MPa"][3] == one.final["sxx_MPa"]


def test_sweep_lhs_and_errors(tmp_path):
    s = mgdriver.sweep(str(COPPER), {"S1": [1.4, 1.6], "Ajc": [80, 100]}, sample="lhs", count=4, seed=7)
    cp = run_cli("sweep", COPPER, "--param", "S1=1.4:1.6", "--param", "Ajc=80:100", "--sample", "lhs",
                 "--count", "4", "--seed", "7", "-o", tmp_path / "l.csv")
    assert cp.returncode == 0
    with open(tmp_path / "l.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert s.values.tolist() == [[float(r[1]), float(r[2])] for r in rows[1:]]
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.sweep(str(COPPER), {"S11": [1.4]})
    assert e.value.keyword == "S11" and "S1" in str(e.value)
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.sweep(str(COPPER), {"Ajc": "80:100"})
    assert e.value.keyword == "Ajc" and "START:STOP:COUNT" in str(e.value)
    # a bad value fails its member only
    s = mgdriver.sweep(str(COPPER), {"rho": [8.96, -1.0]})
    assert s.failed == 1 and s.columns["status"].tolist() == ["ok", "failed"] and "rho" in s.columns["reason"][1]


def test_compare():
    ref = SOURCE / "reference" / "converged" / "copper_uniaxial_strain_1e3.csv"
    r = mgdriver.run(str(COPPER))
    c = mgdriver.compare(r, str(ref), tolerances=str(SOURCE / "reference" / "tolerances.txt"))
    assert c and c.passed and c.scene == "copper_uniaxial_strain_1e3"
    assert c.column("sxx_MPa")["points"] > 0
    assert "compare copper_uniaxial_strain_1e3" in c.report
    cu = mgdriver.Material.from_file(COPPER)
    cu["Ajc"] = 90 * 1.001  # 0.1 % off: fails (README)
    p = mgdriver.Path(cu, temperature=298, thermal="adiabatic", output=201).ramp(1e-4, F11=0.9)
    bad = mgdriver.compare(mgdriver.run(p), str(ref))
    assert not bad and any(not c["passed"] for c in bad.columns)
    assert bad.json["exit_code"] == 1
    loose = mgdriver.compare(mgdriver.run(p), str(ref), tol={"*": 1e-2})
    assert loose.passed
    with pytest.raises(mgdriver.InputError):
        mgdriver.compare(r, str(ref), tol={"sxx_Mpa": 1e-3})


def test_check_and_each(tmp_path, copper_text):
    assert mgdriver.check(str(COPPER)) == []
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.check(copper_text.replace("Tmjc 1356", "Tmjc 200"))
    assert e.value.keyword is not None and e.value.line is not None
    s = mgdriver.sweep(copper_text, {"S1": [1.4, 1.5]}, each=tmp_path / "each")
    assert s.runs is None
    files = sorted(p.name for p in (tmp_path / "each").iterdir())
    assert files == ["member_000000.csv", "member_000001.csv", "members.csv"]
    cu = mgdriver.Material.from_text(copper_text)
    cu["S1"] = 1.4
    one = mgdriver.run(mgdriver.Path(cu, temperature=298, thermal="adiabatic", output=201).ramp(1e-4, F11=0.9))
    assert (tmp_path / "each" / "member_000000.csv").read_text() == one.csv()
