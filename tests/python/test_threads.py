"""The GIL is released in the long calls: two Python threads' sweeps run in parallel; Ctrl-C
(KeyboardInterrupt) stops a long call and raises, well before it would have finished."""
import _thread
import os
import statistics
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


def machine_speedup(car):
    """What the machine gives two threads now: one call on the library's own two threads (no Python)."""
    vary = "rear_axle.roll_stiffness=20000:40000:8"
    one = timed(lambda: cornering.sweep(car, speed=SPEEDS, vary=vary, jobs=1))
    two = timed(lambda: cornering.sweep(car, speed=SPEEDS, vary=vary, jobs=2))
    return one / two


def test_two_threads_run_in_parallel(car):
    variants = 8
    study(car, 2)  # warm: the bundled data read, the pages touched
    # A machine shared with a build is busy at times: up to 5 attempts, each the two threads'
    # speed-up beside what the machine gives one call's two threads at that moment.
    attempts = []
    for _ in range(5):
        speedup, sequential, parallel = threads_speedup(car, variants)
        attempts.append((machine_speedup(car), speedup, sequential, parallel))
        print(f"\ntwo sweeps of {variants * len(SPEEDS)} curves: sequential {sequential:.3f} s, two threads "
              f"{parallel:.3f} s, speed-up {speedup:.2f} (one call with jobs=2: {attempts[-1][0]:.2f}) "
              f"on {os.cpu_count()} cores")
        if (os.cpu_count() or 1) < 2 or speedup > 1.3:
            return
    # Under load single measurements jump about: the machine's median against the threads' best.
    machine = statistics.median(a[0] for a in attempts)
    _, speedup, sequential, parallel = max(attempts, key=lambda a: a[1])
    if machine < 1.3:
        pytest.skip(f"the machine is busy: jobs=2 runs {machine:.2f} times as fast as jobs=1 (median)")
    # Not above 1.3 while the machine gave more: parallel unless far below what the machine gave.
    assert speedup > 0.8 * machine, (f"two threads took {parallel:.3f} s, one after the other {sequential:.3f} s, "
                                     f"while jobs=2 ran {machine:.2f} times as fast as jobs=1 (median)")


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


# ymd and gg: a small call to estimate the length, then one `scale` times as long, interrupted.
DIAGRAMS = {
    "ymd": (lambda car, n: cornering.ymd(car, speed=20, beta_deg="-8:8:201", steer_deg=f"0.2:8:{n}", jobs=1), 100, 25),
    "gg": (lambda car, n: cornering.gg(car, speed=f"10:40:{n}", directions=180, jobs=1), 2, 100),
}


@pytest.mark.parametrize("command", sorted(DIAGRAMS))
def test_keyboard_interrupt_stops_a_diagram(car, command):
    call, small, scale = DIAGRAMS[command]
    start = time.perf_counter()
    call(car, small)
    whole = (time.perf_counter() - start) * scale
    assert whole > 2.0, "the call is too short to tell an interruption from its end"
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        call(car, small * scale)
    took = time.perf_counter() - start
    timer.join()
    print(f"\n{command}: interrupted after {took:.3f} s of a call of about {whole:.1f} s")
    assert took < min(1.5, whole / 2), f"the call stopped after {took:.3f} s; it would take about {whole:.1f} s"

