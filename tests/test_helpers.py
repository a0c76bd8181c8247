"""The test helpers themselves: the -displayfd read that once lost half a display number."""

from __future__ import annotations

import os

import pytest

from helpers.xvfb import _read_line, wait_for


def test_display_number_split_over_two_writes_is_read_whole():
    read_end, write_end = os.pipe()
    try:
        os.write(write_end, b"1")  # Xvfb's first write: part of "12\n"
        calls = []

        def alive() -> bool:  # asked when the pipe is quiet: the server writes the rest then
            if not calls:
                os.write(write_end, b"2\n")
            calls.append(1)
            return True

        assert _read_line(read_end, timeout=30.0, alive=alive) == "12"
        assert calls, "the read stopped at the first chunk"
    finally:
        os.close(read_end)
        os.close(write_end)


def test_display_number_read_ends_when_the_server_dies():
    read_end, write_end = os.pipe()
    try:
        assert _read_line(read_end, timeout=30.0, alive=lambda: False) == ""
    finally:
        os.close(read_end)
        os.close(write_end)


def test_wait_for_names_what_did_not_answer():
    with pytest.raises(TimeoutError, match="the thing never came within 0 s"):
        wait_for("the thing never came", lambda: None, timeout=0.0)
    assert wait_for("x", lambda: 7, timeout=0.0) == 7
