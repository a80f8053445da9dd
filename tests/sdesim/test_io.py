"""Output files: written whole or not at all, with the user's umask (sdesim._io)."""

import os

import pytest

from sdesim._io import write_atomic


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_an_output_file_gets_the_users_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        path = write_atomic(tmp_path / "out.txt", lambda tmp: tmp.write_text("x"))
        # what open() gives a new file under the same mask
        plain = tmp_path / "plain.txt"
        plain.write_text("x")
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == plain.stat().st_mode & 0o777 == 0o666 & ~mask


def test_a_failed_write_leaves_nothing(tmp_path):
    def fail(tmp):
        tmp.write_text("half")
        raise RuntimeError("stopped")

    with pytest.raises(RuntimeError):
        write_atomic(tmp_path / "out.txt", fail)
    assert list(tmp_path.iterdir()) == []
