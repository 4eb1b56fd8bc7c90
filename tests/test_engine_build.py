"""The engine build finds what it needs and tells a terminal what it is doing."""

from __future__ import annotations

import sys

import pytest

from failcast.engine import builder


def test_a_long_build_step_prints_a_line_at_every_heartbeat(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(builder, "HEARTBEAT", 0.2)
    seen = []

    def heartbeat(elapsed: float) -> str:
        seen.append(elapsed)
        return f"still compiling after {elapsed:.1f} s"

    command = [sys.executable, "-c", "import time; time.sleep(1.1)"]
    builder._run(command, tmp_path / "build.log", heartbeat=heartbeat)
    lines = capsys.readouterr().err.splitlines()
    assert len(seen) >= 3 and seen == sorted(seen)
    assert lines[: len(seen)] == [f"failcast-engine: still compiling after {s:.1f} s" for s in seen]


def test_a_failed_build_step_names_its_log(tmp_path):
    log = tmp_path / "build.log"
    with pytest.raises(builder.EngineError, match=f"see {log}"):
        builder._run([sys.executable, "-c", "raise SystemExit(3)"], log)


def test_an_mpi_compiler_wrapper_without_its_header_counts_as_missing(tmp_path, monkeypatch):
    # Debian's openmpi-bin, which esys-particle pulls in, has mpic++ but not mpi.h
    include = tmp_path / "include"
    include.mkdir()
    wrapper = tmp_path / "bin" / "mpic++"
    wrapper.parent.mkdir()
    wrapper.write_text(f"#!/bin/sh\necho {include} {tmp_path / 'absent'}\n")
    wrapper.chmod(0o755)
    monkeypatch.setenv("PATH", f"{wrapper.parent}:/usr/bin:/bin")
    assert not builder._mpi_header_present()
    (include / "mpi.h").write_text("")
    assert builder._mpi_header_present()
