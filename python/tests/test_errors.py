"""Errors are exceptions with the CLI's facts: InputError (file, line, keyword), RunError (time, segment,
partial result)."""
import sys

import numpy as np
import pytest

import mgdriver
from conftest import COPPER, FAIL_TEXT, run_cli


def lineno_of(marker):
    """The line of this file holding marker (the test's own source)."""
    with open(__file__) as f:
        for i, line in enumerate(f, 1):
            if marker in line and "lineno_of" not in line:
                return i
    raise AssertionError(marker)


def test_input_error_in_a_file(tmp_path, copper_text):
    bad = tmp_path / "bad.path"
    bad.write_text(copper_text.replace("  Cjc 0.025", "  Cjcc 0.025"))
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run(str(bad))
    assert e.value.file == str(bad)
    assert e.value.line == 15
    assert e.value.keyword == "Cjcc"
    assert "did you mean 'Cjc'" in str(e.value)
    # the CLI says the same
    cp = run_cli("run", bad, "-o", tmp_path / "x.csv")
    assert cp.returncode == 2 and str(e.value) in cp.stderr
    assert isinstance(e.value, ValueError)


def test_input_error_in_text(copper_text):
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run(copper_text.replace("Ramp 1e-4 F11 0.9", "Ramp 1e-4 F14 0.9"))
    assert e.value.file == "<string>"
    assert e.value.line == 25
    assert e.value.keyword is not None


def test_input_error_of_run_options():
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run(str(COPPER), integrator="cvode-bfd")
    assert "cvode-bdf" in str(e.value)
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run(str(COPPER), rtol=-1)
    assert e.value.keyword == "rtol"
    with pytest.raises(mgdriver.InputError) as e:  # looser than 1e-3: not error-controlled, refused
        mgdriver.run(str(COPPER), rtol=1e-2)
    assert e.value.keyword == "rtol" and "<= 1e-3" in str(e.value)
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run(str(COPPER), columns=["sxx_MPa", "sxx_Mpa"])
    assert "sxx_Mpa" in str(e.value)


def test_missing_file():
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run("no_such_scene.path")
    assert e.value.file == "no_such_scene.path"


def test_input_error_points_at_the_python_line():
    cu = mgdriver.Material.from_file(COPPER)
    p = mgdriver.Path(cu, output=11)
    p.ramp(1e-4, F11=0.9)
    p.ramp(1e-4, F14=0.95)  # the bad segment
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.run(p)
    assert e.value.file == __file__
    assert e.value.line == lineno_of("# the bad segment")
    assert e.value.keyword == "Ramp" and "F14" in str(e.value)
    assert str(e.value).startswith("%s:%d: error: " % (__file__, e.value.line))


def test_material_property_errors():
    cu = mgdriver.Material.from_file(COPPER)
    with pytest.raises(mgdriver.InputError) as e:
        cu["Cjcc"] = 0.03  # misspelled
    assert e.value.file == __file__ and e.value.line == lineno_of("# misspelled")
    assert e.value.keyword == "Cjcc" and "Cjc" in str(e.value)
    with pytest.raises(mgdriver.InputError) as e:
        cu["rho"] = -1  # invalid value
    assert e.value.keyword.lower() == "rho" and e.value.line == lineno_of("# invalid value")
    assert cu["rho"] == 8.96  # unchanged
    with pytest.raises(mgdriver.InputError):
        cu["C0"] = float("nan")
    assert cu["C0"] == 3933
    # an error in the file itself names the file's line
    with pytest.raises(mgdriver.InputError) as e:
        mgdriver.Material.from_text(COPPER.read_text().replace("  G 48000", "  G -5"), _file="cu.path")
    assert (e.value.file, e.value.line) == ("cu.path", 8)


def test_run_error_attributes(tmp_path):
    with pytest.raises(mgdriver.RunError) as e:
        mgdriver.run(FAIL_TEXT, steps=3)
    err = e.value
    assert err.segment == 2
    assert "segment 2 (Ramp, line 12)" in str(err)
    assert err.time is not None and 1e-3 < err.time <= 2e-3
    part = err.result
    assert isinstance(part, mgdriver.Result) and not part.ok
    assert len(part) > 0
    assert part.provenance["status"] != "ok" or part.provenance.get("failure")
    # the partial rows are the CLI's OUT.partial.csv
    (tmp_path / "fail.path").write_text(FAIL_TEXT)
    cp = run_cli("run", tmp_path / "fail.path", "-o", tmp_path / "f.csv", "--steps", 3)
    assert cp.returncode == 1
    assert part.csv() == (tmp_path / "f.partial.csv").read_text()
    assert err.time >= float(part.columns["t_s"][-1])


def test_type_errors():
    with pytest.raises(TypeError):
        mgdriver.run(42)
    cu = mgdriver.Material.from_file(COPPER)
    with pytest.raises(TypeError):
        cu["S1"] = [1.5]
    with pytest.raises(mgdriver.InputError):
        cu["S1"] = "abc"
    assert cu["S1"] == 1.5


def test_input_warnings(copper_text):
    text = copper_text.replace("  S1 1.5", "  S0 1.5")
    with pytest.warns(mgdriver.InputWarning, match=r"<string>:5: warning: .*S0"):
        r = mgdriver.run(text)
    assert r.warnings and r.warnings[0][0] == "<string>:5: "
    assert mgdriver.run(copper_text.replace("  S1 1.5", "  S0 1.5").replace("S0", "S1")).warnings == []
    cu = mgdriver.Material.from_text(copper_text)
    cu["S0"] = 1.5  # deprecated alias
    assert cu.warnings[0][0] == "%s:%d: " % (__file__, lineno_of("# deprecated alias"))
    assert cu["S1"] == 1.5


def test_run_error_of_a_python_path_names_the_python_line():
    cu = mgdriver.Material.from_text(FAIL_TEXT)
    p = mgdriver.Path(cu, output="every")
    p.ramp(1e-3, F11=1.2)
    p.ramp(1e-3, F11=3)  # fails
    with pytest.raises(mgdriver.RunError) as e:
        mgdriver.run(p, steps=3)
    assert e.value.segment == 2
    assert "segment 2 (Ramp, %s:%d)" % (__file__, lineno_of("# fails")) in str(e.value)
