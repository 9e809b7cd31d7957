"""Thread safety, GIL release and Ctrl-C."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import armplan
from conftest import uniform


def test_plans_from_two_threads(scene):
    # Two Python threads plan on one checker at once; each result equals the
    # same seed planned alone.
    c = scene.checker
    queries = scene.queries
    expected = {
        (i, seed): armplan.plan(c, queries[i].start, queries[i].goal, seed=seed).path
        for i in (0, 1)
        for seed in range(1, 6)
    }
    got = {}
    errors = []
    barrier = threading.Barrier(2)

    def work(i):
        try:
            barrier.wait()
            for seed in range(1, 6):
                q = queries[i]
                got[(i, seed)] = armplan.plan(c, q.start, q.goal, seed=seed).path
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert set(got) == set(expected)
    for k in expected:
        np.testing.assert_array_equal(got[k], expected[k])


def count_while(fn):
    """Runs ``fn`` while another Python thread counts; returns the count
    reached during ``fn`` and ``fn``'s wall time."""
    stop = threading.Event()
    started = threading.Event()
    n = [0]

    def counter():
        started.set()
        while not stop.is_set():
            n[0] += 1

    t = threading.Thread(target=counter)
    t.start()
    started.wait()
    before = n[0]
    t0 = time.perf_counter()
    fn()
    dt = time.perf_counter() - t0
    during = n[0] - before
    stop.set()
    t.join()
    return during, dt


def test_planning_releases_the_gil(scene):
    q = scene.queries[0]
    # RRT* is anytime: it plans until its time limit, 0.4 s here.
    during, dt = count_while(
        lambda: armplan.plan(scene.checker, q.start, q.goal, planner="rrt-star", time_limit=0.4)
    )
    assert dt >= 0.4
    # A Python loop counts millions per second; while holding the GIL the
    # planner would let it run only at switch intervals (5 ms), a handful
    # of iterations each.
    assert during > 100_000, during


def test_batch_check_releases_the_gil(scene):
    rng = np.random.default_rng(3)
    q = uniform(scene.robot, 200_000, rng)
    during, dt = count_while(lambda: scene.checker.is_valid_many(q, parallel=False))
    assert dt > 0.01
    assert during > 10_000, (during, dt)


def ctrl_c():
    """A real SIGINT to this process, as Ctrl-C sends."""
    os.kill(os.getpid(), signal.SIGINT)


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="POSIX signals")
def test_ctrl_c_stops_planning(scene):
    q = scene.queries[0]
    timer = threading.Timer(0.3, ctrl_c)
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        armplan.plan(scene.checker, q.start, q.goal, planner="rrt-star", time_limit=30.0)
    dt = time.perf_counter() - t0
    timer.cancel()
    assert 0.25 < dt < 2.0, dt
    # The checker is still usable afterwards.
    p = armplan.plan(scene.checker, q.start, q.goal)
    assert len(p.path) >= 2


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
def test_ctrl_c_stops_a_roadmap(scene):
    timer = threading.Timer(0.3, ctrl_c)
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        # Lazy (no edge checks): about 10 s uninterrupted on this machine.
        armplan.Roadmap.build(scene.checker, nodes=2_000_000, lazy=True)
    assert time.perf_counter() - t0 < 3.0


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
def test_python_sigint_handler_is_back_after_planning(scene):
    # The program's own handler still gets SIGINT after a plan, and one
    # that comes during a plan reaches it too (once the plan returns).
    q = scene.queries[0]
    seen = []
    old = signal.signal(signal.SIGINT, lambda *_: seen.append(time.perf_counter()))
    try:
        timer = threading.Timer(0.2, ctrl_c)
        timer.start()
        # The handler does not raise: the stopped plan ends as cancelled.
        with pytest.raises(armplan.PlanningError, match="cancelled"):
            armplan.plan(scene.checker, q.start, q.goal, planner="rrt-star", time_limit=5.0)
        timer.join()
        assert len(seen) == 1
        ctrl_c()
        time.sleep(0.05)
        assert len(seen) == 2
    finally:
        signal.signal(signal.SIGINT, old)
