"""No leak: 1e4 runs of a very short path (and 1e3 input errors), every result's columns, final, stats and
provenance read; the resident set size stays flat (a leaked run holds its scene, rows and report: about
8 kB each, so 9000 of them would add 70 MB against the 2 MB allowed)."""
import gc

import mgdriver

TEXT = """Material "cu","Copper","MGEOSMaterial"
  C0 3933
  S1 1.5
  gamma0 1.99
  rho 8.96
  G 48000
  Cv 385
  hardening "JohnsonCook"
  Ajc 90
  Bjc 292
  njc .31
  Tmjc 1356
Done
Path
  Output rows 3
  Ramp 1e-6 F11 0.999
Done
"""


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4  # pages of 4 kB


BAD = TEXT.replace("S1 1.5", "S1 -x")


def loop(n):
    for i in range(n):
        # the fixed-step scheme and (every 4th run) the default SUNDIALS integrator
        r = mgdriver.run(TEXT, steps=4) if i % 4 else mgdriver.run(TEXT, rtol=1e-6)
        _ = r.columns["sxx_MPa"][-1], r.final["T_K"], r.stats["steps"], r.provenance["integrator"]
        if i % 10 == 0:
            try:
                mgdriver.run(BAD)
            except mgdriver.InputError:
                pass


def test_ten_thousand_runs_memory_stable():
    loop(1000)  # warm up: allocator pools, lazily imported modules
    gc.collect()
    before = rss_kb()
    loop(9000)
    gc.collect()
    grown = rss_kb() - before
    print("RSS grew by %d kB over 9000 runs (+ 900 input errors)" % grown)
    assert grown < 2048, grown
