"""`regolith analyze`: the fixed JSON contract, the human table and bad input (exit 2, one line)."""

import json
import math
import subprocess
import sys
import warnings

import pytest

from regolith_ref import Body
from regolith_ref.cli import main

BASE_KEYS = {"gamma", "e", "A1", "A2", "omega_sh", "omega_sh_minor", "omega_th"}
BAND_KEYS = {"omega_minus", "omega_plus", "nu_c_minus", "nu_c_plus"}
POINT_KEYS = {"b1", "b2", "psi_static", "u_lift_minus", "u_lift_plus"}


def _json(capsys, *argv):
    assert main(["analyze", *argv, "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1  # one JSON object on one line
    return json.loads(out)


def test_json_keys_grow_with_the_flags(capsys):
    body = Body(0.4)
    out = _json(capsys, "--mu-e", "0.4")
    assert BASE_KEYS <= set(out) and not (BAND_KEYS | POINT_KEYS | {"regime"}) & set(out)
    assert out["omega_sh"] == body.omega_sh and out["A2"] == body.A2
    out = _json(capsys, "--mu-e", "0.4", "--delta-deg", "4")
    assert BASE_KEYS | BAND_KEYS <= set(out) and "regime" not in out
    assert out["omega_minus"] == body.static_band(4.0).omega_minus
    out = _json(capsys, "--mu-e", "0.4", "--omega", "0.34")
    assert out["regime"] == "pre-critical"  # δ = 0 when no --delta-deg
    out = _json(capsys, "--mu-e", "0.4", "--delta-deg", "12", "--omega", "-0.34", "--nu", "0.5")
    assert out["regime"] == "critical" and BASE_KEYS | BAND_KEYS | POINT_KEYS <= set(out)
    assert out["b1"] == float(body.b1(0.5, -0.34)) and out["psi_static"] == float(body.psi(0.5, -0.34))
    assert out["u_lift_minus"] < 0 < out["u_lift_plus"]
    assert all(isinstance(out[k], (int, float)) and math.isfinite(out[k]) for k in BASE_KEYS | POINT_KEYS)


def test_no_lift_off_velocity_is_null_not_nan(capsys):
    """Where no velocity keeps contact the JSON says null (valid JSON, never NaN)."""
    out = _json(capsys, "--mu-e", "0.4", "--omega", "-1.2", "--nu", "0")
    assert out["regime"] == "shedding" and out["u_lift_minus"] is None and out["u_lift_plus"] is None


def test_human_table(capsys):
    assert main(["analyze", "--mu-e", "0.4", "--delta-deg", "4", "--omega", "0.34"]) == 0
    out = capsys.readouterr().out
    assert "omega_sh" in out and "1.060972274" in out and "pre-critical" in out


@pytest.mark.parametrize("argv,flag", [
    (["--mu-e", "0"], "--mu-e"), (["--mu-e", "-1"], "--mu-e"), (["--mu-e", "nan"], "--mu-e"),
    (["--mu-e", "inf"], "--mu-e"), (["--mu-e", "abc"], "--mu-e"),
    (["--mu-e", "0.4", "--delta-deg", "90"], "--delta-deg"),
    (["--mu-e", "0.4", "--delta-deg", "-1"], "--delta-deg"),
    (["--mu-e", "0.4", "--delta-deg", "x"], "--delta-deg"),
    (["--mu-e", "0.4", "--omega", "1e400"], "--omega"),
    (["--mu-e", "0.4", "--nu", "1"], "--nu"),
    (["--mu-e", "0.4", "--omega", "1", "--nu", "nan"], "--nu"),
    ([], "--mu-e"),
])
def test_bad_input_exits_2_with_one_line(capsys, argv, flag):
    assert main(["analyze", *argv, "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0]


def test_console_script_reports_bad_input_without_traceback():
    result = subprocess.run([sys.executable, "-m", "regolith_ref.cli", "analyze", "--mu-e", "0"],
                            capture_output=True, text=True)
    assert result.returncode == 2 and result.stdout == ""
    assert "Traceback" not in result.stderr and "[1e-06, 50]" in result.stderr


@pytest.mark.parametrize("argv", [["--mu-e", "0.4", "--omega", "1e155", "--nu", "1"],
                                  ["--mu-e", "50", "--omega", "1e150", "--nu", "0", "--json"]])
def test_a_rotation_rate_that_would_overflow_is_refused_with_its_range(capsys, argv):
    assert main(["analyze", *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.strip().splitlines() == [
        f"regolith: error: --omega must be a number in [-1e+06, 1e+06] (got {argv[3]!r})"]


@pytest.mark.parametrize("mu_e", ["1e-6", "0.4", "50"])
@pytest.mark.parametrize("omega", ["-1e6", "1e6"])
def test_the_extremes_of_the_accepted_range_give_finite_json_without_warnings(capsys, mu_e, omega):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for nu in ("0", "1", "3"):
            out = _json(capsys, "--mu-e", mu_e, "--delta-deg", "89", f"--omega={omega}", "--nu", nu)
            assert all(math.isfinite(v) for v in out.values() if isinstance(v, float))


def test_version_names_the_package_version():
    from regolith_ref import __version__

    result = subprocess.run([sys.executable, "-m", "regolith_ref.cli", "--version"], capture_output=True, text=True)
    assert result.returncode == 0 and result.stdout == f"regolith {__version__}\n" and result.stderr == ""
