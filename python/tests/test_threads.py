"""The GIL is released while the library works: two threads run at the same time.

The proof that does not depend on the machine's load: each run records (inside the library, after
releasing the GIL) when its work started and ended, on the clock of time.monotonic.  Had the call kept
the GIL, the second thread could not even enter its call before the first returned, so the two
intervals could never overlap.  The speed-up of two threads over serial is reported, and checked when
the threads got two cores (on a loaded two-core machine there may be none to gain)."""
import os
import threading
import time

import mgdriver
from conftest import SOURCE

SCENE = str(SOURCE / "paths" / "copper_shock_release.path")  # about 0.2 s a run


def one(res, i):
    t0 = time.monotonic()
    r = mgdriver.run(SCENE)
    res[i] = (r._h.nogil_interval, time.monotonic() - t0)


def test_two_threads_overlap():
    mgdriver.run(SCENE)  # warm up
    best_overlap = 0.0
    for attempt in range(3):
        res = [None, None]
        ts = [threading.Thread(target=one, args=(res, i)) for i in range(2)]
        w0, c0 = time.monotonic(), time.process_time()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        wall_concurrent = time.monotonic() - w0
        cores = (time.process_time() - c0) / wall_concurrent  # CPU seconds per second: > 1 is parallel
        (a0, a1), _ = res[0]
        (b0, b1), _ = res[1]
        assert a0 <= a1 and b0 <= b1
        overlap = max(0.0, min(a1, b1) - max(a0, b0)) / min(a1 - a0, b1 - b0)
        best_overlap = max(best_overlap, overlap)
        s0 = time.monotonic()
        mgdriver.run(SCENE)
        mgdriver.run(SCENE)
        wall_serial = time.monotonic() - s0
        print("attempt %d: overlap %.2f of the shorter run, %.2f cores busy, concurrent/serial wall %.2f (load %.1f)"
              % (attempt, overlap, cores, wall_concurrent / wall_serial, os.getloadavg()[0]))
        if overlap > 0.5:
            break
    assert best_overlap > 0.5
    # Beating serial needs a second core: when the two threads did get two (CPU time over wall above 1.5,
    # impossible with the GIL held), the concurrent runs must also take clearly less than serial ones.
    if cores > 1.5:
        assert wall_concurrent < 0.9 * wall_serial


def test_sweep_threads_release_the_gil():
    """While a sweep runs on its threads, a Python thread keeps running (the GIL is free)."""
    ticks = []
    stop = threading.Event()

    def heartbeat():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.002)

    h = threading.Thread(target=heartbeat)
    h.start()
    t0 = time.monotonic()
    s = mgdriver.sweep(SCENE, {"S1": [1.45, 1.5, 1.55]}, jobs=2)
    t1 = time.monotonic()
    stop.set()
    h.join()
    assert s.failed == 0
    mid = [t for t in ticks if t0 + 0.25 * (t1 - t0) < t < t1 - 0.25 * (t1 - t0)]
    assert len(mid) >= 3, (len(ticks), t1 - t0)
