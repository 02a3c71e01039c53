"""Case files through their subcommands (``critvel.run``): the summary as a dict, the outputs
written as by the command line, the progress reported, Ctrl-C stopping a 3D run as the
command line's does, and a diverged 3D run raising NumericalError."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import critvel


def short_fem(examples, tmp_path, duration):
    """examples/fem-quick.toml with a shorter passage (s)."""
    text = (examples / "fem-quick.toml").read_text()
    case = tmp_path / "fem.toml"
    case.write_text(text.replace("[fem]\n", f"[fem]\nduration = {duration}\n", 1))
    return case


def test_speed_returns_its_summary_and_writes_its_outputs(examples, tmp_path):
    out = tmp_path / "speed"
    summary = critvel.run(examples / "profile3-ballasted.toml", out=out)
    assert summary["provenance"]["command"] == "speed"
    assert json.loads((out / "summary.json").read_text()) == summary
    assert (out / "dispersion.csv").is_file() and (out / "dispersion.png").is_file()
    assert abs(critvel.speed(examples / "profile3-ballasted.toml").critical_speed / 78.22 - 1) < 2e-3


def test_every_subcommand_is_found_from_the_case(examples, tmp_path):
    seen = []
    screen = critvel.run(examples / "screen-line.toml", out=tmp_path / "screen",
                         progress=lambda label, done, total: seen.append((label, done, total)))
    assert screen["provenance"]["command"] == "screen"
    assert (tmp_path / "screen" / "screening.csv").is_file()
    study = critvel.run(examples / "study-site.toml", out=tmp_path / "study", progress=False)
    assert study["provenance"]["command"] == "study"
    # The cost budget of --max-minutes / --force.
    with pytest.raises(ValueError, match="estimated at about"):
        critvel.run(examples / "study-site.toml", out=tmp_path / "tiny", max_minutes=1e-6,
                    progress=False)
    assert not (tmp_path / "tiny").exists()
    forced = critvel.run(examples / "study-site.toml", out=tmp_path / "forced",
                         max_minutes=1e-6, force=True, progress=False)
    assert forced["provenance"]["command"] == "study"
    daf = critvel.run(examples / "winkler-beam.toml", out=tmp_path / "daf", progress=False)
    assert daf["provenance"]["command"] == "daf"
    assert "wavenumber_grid" in daf and (tmp_path / "daf" / "peaks.csv").is_file()


def test_fem_runs_with_its_progress(examples, tmp_path):
    seen = []
    summary = critvel.run(short_fem(examples, tmp_path, 0.1), out=tmp_path / "fem",
                          progress=lambda label, done, total: seen.append((label, done, total)))
    assert summary["steps"] > 0 and summary["max_downward"] > 0
    assert (tmp_path / "fem" / "receivers.csv").is_file()
    provenance = summary["provenance"]
    assert provenance["command"] == "fem" and provenance["precision"] in ("single", "double")
    assert provenance["kernel"] in ("avx2-fma", "portable")
    if seen:  # reported every 100 ms: a run shorter than that reports nothing
        assert all(label == "fem" and total >= summary["steps"] - 16 for label, _, total in seen)


CHILD = textwrap.dedent(
    """
    import os, signal, sys, time
    import critvel
    # Ctrl-C raises KeyboardInterrupt even where the run was started with SIGINT ignored (a
    # background job), as in an interactive session.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    case, out = sys.argv[1], sys.argv[2]
    def progress(label, done, total):
        if done > 0:
            print("running", flush=True)
    start = time.time()
    try:
        critvel.run(case, out=out, progress=progress)
    except KeyboardInterrupt:
        left = sorted(n for n in os.listdir(os.path.dirname(out)) if n.startswith(os.path.basename(out)))
        print("interrupted", left, flush=True)
        sys.exit(0)
    print("finished", flush=True)
    sys.exit(1)
    """
)


def test_ctrl_c_stops_a_fem_run_with_its_outputs_so_far(examples, tmp_path):
    case = short_fem(examples, tmp_path, 5.0)  # minutes of stepping if not stopped
    out = tmp_path / "out"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(case), str(out)],
                             stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "running"
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        last = ""
        for line in child.stdout:
            last = line.strip()
        child.wait(timeout=60)
        stopped_after = time.monotonic() - sent
    finally:
        child.kill()
    # As the command line's Ctrl-C: the outputs so far, marked partial, with the checkpoint.
    assert last == "interrupted ['out']", last
    assert child.returncode == 0
    assert stopped_after < 10, stopped_after
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False and "interrupted" in summary["partial"]
    assert (out / "checkpoint.bin").is_file()


def test_a_diverged_fem_run_raises_numerical_error(tmp_path):
    # tests/common/fem_small.toml with both clays at 100 kPa under two 10 MN axles for 0.4 s
    # (as crates/critvel-cli/tests/suite/fem.rs): the rail passes the 1 m divergence bound.
    small = Path(__file__).resolve().parents[2] / "critvel-cli/tests/common/fem_small.toml"
    text = small.read_text()
    for old, new in [
        ("load = 180e3 }, { position = 2.7, load = 180e3", "load = 1e7 }, { position = 2.7, load = 1e7"),
        ("youngs_modulus = 20e6", "youngs_modulus = 1e5"),
        ("youngs_modulus = 80e6", "youngs_modulus = 1e5"),
        ("duration = 0.15", "duration = 0.4"),
        ("speed = 40.0\n", "speed = 40.0\nmax_frequency = 0.5\n"),
    ]:
        assert old in text, old
        text = text.replace(old, new, 1)
    case = tmp_path / "mud.toml"
    case.write_text(text)
    with pytest.raises(critvel.NumericalError, match="became unstable"):
        critvel.run(case, out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()
