"""ftc.OnlineController's clock: the statuses a real control thread's sample times get."""

import numpy as np
import pytest

import ftc


@pytest.fixture()
def c():
    return ftc.OnlineController("paper-fault")


Q, QD = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.2, -0.3])


def test_the_status_constants_are_the_c_codes():
    assert [ftc.STATUS_OK, ftc.STATUS_OBSERVER_DIVERGED, ftc.STATUS_SAMPLES_MISSED, ftc.STATUS_EARLY_SAMPLE] == [0, 5, 6, 7]
    assert [ftc.STATUS_REPEATED_TIMESTAMP, ftc.STATUS_BACKWARD_TIMESTAMP, ftc.STATUS_CLOCK_JUMP] == [8, 9, 10]


def test_repeated_backward_missed_early_and_jump(c):
    h = c.sample_period
    first = c.step(0.0, Q, QD)
    assert c.status == ftc.STATUS_OK and c.torque_valid
    tau = c.step(h, Q, QD)
    assert c.status == ftc.STATUS_OK

    again = c.step(h, Q + 0.01, QD)
    assert c.status == ftc.STATUS_REPEATED_TIMESTAMP and not c.torque_valid
    assert np.array_equal(again, tau), "a repeat returns the previous torque"
    assert "repeats" in c.status_message

    back = c.step(0.5 * h, Q, QD)
    assert c.status == ftc.STATUS_BACKWARD_TIMESTAMP
    assert np.array_equal(back, tau), "the safe torque (hold): the last good one"

    c.step(2.05 * h, Q, QD)
    assert c.status == ftc.STATUS_OK, "jitter within 10 % of h"
    missed = c.step(5.05 * h, Q, QD)
    assert c.status == ftc.STATUS_SAMPLES_MISSED and c.torque_valid
    assert np.all(np.isfinite(missed)) and "missed" in c.status_message
    c.step(5.5 * h, Q, QD)
    assert c.status == ftc.STATUS_EARLY_SAMPLE and c.torque_valid

    c.step(1e9, Q, QD)
    assert c.status == ftc.STATUS_CLOCK_JUMP and not c.torque_valid
    c.step(1e9 + h, Q, QD)
    assert c.status == ftc.STATUS_OK, "after the jump's reset any later t starts afresh"
    assert np.all(np.isfinite(first))


def test_the_brief_sequence_no_longer_returns_ok_each_time(c):
    got = []
    for t in (1.0, 0.5, 0.5, 1e9):
        c.step(t, Q, QD)
        got.append(c.status)
    assert got == [ftc.STATUS_OK, ftc.STATUS_BACKWARD_TIMESTAMP, ftc.STATUS_BACKWARD_TIMESTAMP, ftc.STATUS_CLOCK_JUMP]
