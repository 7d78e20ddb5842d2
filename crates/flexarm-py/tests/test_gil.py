"""Long calls release the GIL: two threads run two thesis moves in about the time of one."""

from __future__ import annotations

import multiprocessing
import multiprocessing.pool
import os
import threading
import time

import pytest

import flexarm


def thesis_move() -> None:
    flexarm.run(set={"outputs.plots": False})  # the default job: 4 s simulated


def wall(threads: int) -> float:
    ts = [threading.Thread(target=thesis_move) for _ in range(threads)]
    t0 = time.perf_counter()
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return time.perf_counter() - t0


def test_python_threads_run_while_a_simulation_runs() -> None:
    count = 0
    stop = threading.Event()

    def spin() -> None:
        nonlocal count
        while not stop.is_set():
            count += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        time.sleep(0.01)
        before = count
        thesis_move()
        during = count - before
    finally:
        stop.set()
        t.join()
    # With the GIL held for the whole run the spinning thread would not advance at all.
    assert during > 10_000, during


def move_in_process(_: int) -> None:
    thesis_move()


def process_wall(pool: multiprocessing.pool.Pool, n: int) -> float:
    t0 = time.perf_counter()
    pool.map(move_in_process, range(n), chunksize=1)
    return time.perf_counter() - t0


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs 2 cores")
def test_two_threads_take_about_the_time_of_one() -> None:
    thesis_move()  # warm up
    # A move takes about 50 ms, so one run is at the mercy of a single interruption (and of a
    # one-off compile of the model's derivatives after its first 500 Jacobians): the best of
    # five.
    one = min(wall(1) for _ in range(5))
    two = min(wall(2) for _ in range(5))
    ratio = two / one
    # The same with two processes (no GIL to share) tells what the machine gives now: on
    # an idle 2-core machine about 1, on one loaded by other work up to 2.
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        process_wall(pool, 2)
        p1 = min(process_wall(pool, 1) for _ in range(5))
        p2 = min(process_wall(pool, 2) for _ in range(5))
    machine = p2 / p1
    print(f"one move {one:.3f} s, two on two threads {two:.3f} s (ratio {ratio:.2f}); "
          f"two processes: ratio {machine:.2f}")
    # Serialized by the GIL the ratio would be 2 on an idle machine; generous bounds.
    assert ratio < max(1.6, 1.3 * machine), (ratio, machine)
