"""The GIL is released in the long calls: two Python threads' sweeps run in parallel; Ctrl-C
(KeyboardInterrupt) stops a long call and raises, well before it would have finished."""
import _thread
import os
import threading
import time

import pytest

import cornering

# A study of 30 curves per variant (u = 10 ... 39 m/s), one thread each.
SPEEDS = list(range(10, 40))


def study(car, variants):
    return cornering.sweep(car, speed=SPEEDS, vary=f"rear_axle.roll_stiffness=20000:40000:{variants}", jobs=1)


def timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def threads_speedup(car, variants):
    """Two sweeps one after the other, over two sweeps in two threads at once (wall times)."""
    results = [None, None]

    def run(k):
        results[k] = study(car, variants)

    sequential = timed(lambda: (run(0), run(1)))
    first = results[0]
    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    parallel = timed(lambda: ([t.start() for t in threads], [t.join() for t in threads]))
    for r in results:  # the same answers from the threads
        assert r.rows == first.rows and (r["delta"] == first["delta"]).all()
    return sequential / parallel, sequential, parallel


def test_two_threads_run_in_parallel(car):
    variants = 8
    study(car, 2)  # warm: the bundled data read, the pages touched
    best = (0.0, 0.0, 0.0)
    for _ in range(5):  # the best of a few: a machine shared with a build is busy at times
        best = max(best, threads_speedup(car, variants))
        if best[0] > 1.3:
            break
    speedup, sequential, parallel = best
    print(f"\ntwo sweeps of {variants * len(SPEEDS)} curves: sequential {sequential:.3f} s, two threads "
          f"{parallel:.3f} s, speed-up {speedup:.2f} on {os.cpu_count()} cores")
    if (os.cpu_count() or 1) < 2 or speedup > 1.3:
        return
    # Not parallel: the GIL held, or no second core free now? One call on two threads (the
    # library's own parallel_for, no Python in it) says what the machine gives.
    one = timed(lambda: cornering.sweep(car, speed=SPEEDS, vary="rear_axle.roll_stiffness=20000:40000:16", jobs=1))
    two = timed(lambda: cornering.sweep(car, speed=SPEEDS, vary="rear_axle.roll_stiffness=20000:40000:16", jobs=2))
    if one / two < 1.3:
        pytest.skip(f"the machine is busy: jobs=2 runs only {one / two:.2f} times as fast as jobs=1, "
                    f"two threads {speedup:.2f}")
    assert speedup > 1.3, (f"two threads took {parallel:.3f} s, one after the other {sequential:.3f} s, "
                           f"while jobs=2 runs {one / two:.2f} times as fast as jobs=1")


def test_keyboard_interrupt_stops_a_long_call(car):
    # metrics of 200 variants x 30 curves: some seconds; its length estimated from 5 variants.
    start = time.perf_counter()
    cornering.metrics(car, speed=SPEEDS, vary="rear_axle.roll_stiffness=20000:40000:5", jobs=1)
    whole = (time.perf_counter() - start) * 200 / 5
    assert whole > 2.0, "the call is too short to tell an interruption from its end"

    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        cornering.metrics(car, speed=SPEEDS, vary="rear_axle.roll_stiffness=20000:40000:200", jobs=1)
    took = time.perf_counter() - start
    timer.join()
    print(f"\ninterrupted after {took:.3f} s of a call of about {whole:.1f} s")
    assert took < min(1.5, whole / 2), f"the call stopped after {took:.3f} s; it would take about {whole:.1f} s"
    # and the module works on afterwards
    assert cornering.sweep(car, speed=[20]).rows > 10
