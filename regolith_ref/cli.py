"""The ``regolith`` command: a thin layer over the API.

Bad input exits with status 2 and one line on stderr naming the flag and its allowed range.
"""

import argparse
import json
import math
import sys

from regolith_ref.body import MU_E_MAX, MU_E_MIN, Body


class UsageError(Exception):
    """A bad command line: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def _number(flag, text, allowed, check):
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{flag} must be {allowed} (got {text!r})") from None
    if not math.isfinite(value) or not check(value):
        raise UsageError(f"{flag} must be {allowed} (got {text!r})")
    return value


def _parser():
    parser = _Parser(prog="regolith", description="Regolith flow on a rotating, gravitating ellipse.")
    commands = parser.add_subparsers(dest="command", required=True)
    analyze = commands.add_parser("analyze", help="closed-form body analysis of §3 of the paper")
    analyze.add_argument("--mu-e", required=True, help="body shape μ_E (γ = tanh μ_E)")
    analyze.add_argument("--delta-deg", help="basal friction angle δ in degrees, [0, 90)")
    analyze.add_argument("--omega", help="non-dimensional rotation rate ω, either sign")
    analyze.add_argument("--nu", help="surface angle ν in radians (needs --omega)")
    analyze.add_argument("--json", action="store_true", help="one JSON object on stdout")
    return parser


def analyze(args):
    """The body analysis as an ordered dict of the contract's keys."""
    mu_e = _number("--mu-e", args.mu_e, f"a finite number in [{MU_E_MIN:g}, {MU_E_MAX:g}]",
                   lambda v: MU_E_MIN <= v <= MU_E_MAX)
    delta = None if args.delta_deg is None else _number(
        "--delta-deg", args.delta_deg, "a number of degrees in [0, 90)", lambda v: 0.0 <= v < 90.0)
    omega = None if args.omega is None else _number("--omega", args.omega, "a finite number", lambda v: True)
    if args.nu is not None and omega is None:
        raise UsageError("--nu needs --omega (the fields at ν depend on the rotation rate)")
    nu = None if args.nu is None else _number("--nu", args.nu, "a finite number of radians", lambda v: True)

    body = Body(mu_e)
    out = {"mu_e": mu_e, "gamma": body.gamma, "e": body.e, "A1": body.A1, "A2": body.A2,
           "omega_sh": body.omega_sh, "omega_sh_minor": body.omega_sh_minor, "omega_th": body.omega_th}
    if delta is not None:
        band = body.static_band(delta)
        out.update(delta_deg=delta, omega_minus=band.omega_minus, omega_plus=band.omega_plus,
                   nu_c_minus=band.nu_c_minus, nu_c_plus=band.nu_c_plus)
    if omega is not None:
        out.update(omega=omega, regime=body.regime(omega, 0.0 if delta is None else delta))
    if nu is not None:
        u_minus, u_plus = body.lift_off(nu, omega)
        out.update(nu=nu, b1=float(body.b1(nu, omega)), b2=float(body.b2(nu, omega)),
                   psi_static=float(body.psi(nu, omega)),
                   u_lift_minus=_finite_or_none(u_minus), u_lift_plus=_finite_or_none(u_plus))
    return out


def _finite_or_none(value):
    value = float(value)
    return value if math.isfinite(value) else None


_MEANING = {
    "mu_e": "body shape μ_E", "gamma": "axes ratio γ = a2/a1", "e": "eccentricity",
    "A1": "shape tensor, major axis", "A2": "shape tensor, minor axis",
    "omega_sh": "shedding rate √A1 (major axis)", "omega_sh_minor": "shedding rate √A2 (minor axis)",
    "omega_th": "threshold rate (b2 ≡ 0)", "delta_deg": "basal friction angle δ (degrees)",
    "omega_minus": "static band, lower bound ω−", "omega_plus": "static band, upper bound ω+",
    "nu_c_minus": "first yield below ω− (rad)", "nu_c_plus": "first yield above ω+ (rad)",
    "omega": "rotation rate ω", "regime": "zone of (ω, δ)", "nu": "surface angle ν (rad)",
    "b1": "normal effective gravity", "b2": "tangential effective gravity",
    "psi_static": "ψ at rest (P11(0) = −ψh)", "u_lift_minus": "retrograde lift-off velocity",
    "u_lift_plus": "prograde lift-off velocity",
}


def _table(out):
    rows = []
    for key, value in out.items():
        text = value if isinstance(value, str) else ("none" if value is None else f"{value:.10g}")
        rows.append(f"{key:<15} {text:>22}   {_MEANING[key]}")
    return "\n".join(rows)


def main(argv=None):
    try:
        args = _parser().parse_args(argv)
        out = analyze(args)
    except UsageError as error:
        print(f"regolith: error: {error}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(out, allow_nan=False))
    else:
        print(_table(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
