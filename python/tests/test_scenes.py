"""On every shipped scene (paths/*.path) mgdriver.run equals the CLI's CSV bit for bit, and its
provenance is the CLI's (but the output name and the timings)."""
import csv
import json

import numpy as np
import pytest

import mgdriver
from conftest import SCENES, run_cli


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(c) if c else np.nan for c in r] for r in rows[1:]], dtype=float)
    return names, data


def strip(d):
    """The provenance without what differs between two runs of one scene: the output name, wall times."""
    if isinstance(d, dict):
        return {k: strip(v) for k, v in d.items() if k not in ("output_csv", "wall_s")}
    if isinstance(d, list):
        return [strip(v) for v in d]
    return d


@pytest.mark.parametrize("scene", SCENES, ids=[p.stem for p in SCENES])
def test_bit_for_bit_with_cli(scene, tmp_path):
    out = tmp_path / (scene.stem + ".csv")
    cp = run_cli("run", scene, "-o", out)
    assert cp.returncode == 0, cp.stderr
    names, data = read_csv(out)
    r = mgdriver.run(str(scene))
    assert r.names == names
    assert len(r) == data.shape[0]
    for j, n in enumerate(names):
        a, b = r.columns[n], data[:, j]
        assert a.dtype == np.float64
        # bit for bit: the same 64-bit patterns, NaN exactly where the CSV cell is empty
        assert np.array_equal(np.isnan(a), np.isnan(b)), n
        ok = ~np.isnan(b)
        assert np.array_equal(a[ok].view(np.uint64), b[ok].view(np.uint64)), n
    # the CSV text itself, and the provenance (hash, integrator, tolerances, notes, skipped physics)
    text = out.read_text()
    assert r.csv() == text
    prov_cli = json.loads((tmp_path / (scene.stem + ".provenance.json")).read_text())
    assert strip(r.provenance) == strip(prov_cli)
    assert list(r.final) == names
    assert np.array_equal(np.array([r.final[n] for n in names]), data[-1], equal_nan=True)

def test_write_is_the_cli_output(tmp_path):
    scene = SCENES[0]
    r = mgdriver.run(scene)  # os.PathLike
    r.write(tmp_path / "py.csv")
    cp = run_cli("run", scene, "-o", tmp_path / "cli.csv")
    assert cp.returncode == 0
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    prov = json.loads((tmp_path / "py.provenance.json").read_text())
    assert prov["output_csv"] == str(tmp_path / "py.csv")
