"""Strong-stability-preserving Runge–Kutta methods as data (Shu & Osher 1988; Gottlieb, Shu &
Tadmor 2001, (4.1)–(4.2)).

Each method is its list of weights a_i in the Shu–Osher form
q⁽ⁱ⁾ = a_i q⁽⁰⁾ + (1 − a_i)(q⁽ⁱ⁻¹⁾ + τ L(q⁽ⁱ⁻¹⁾)): convex combinations of forward-Euler steps,
so positivity of q₁ under τ a ≤ Δν/2 carries over to the full step.
"""

SSP = {
    "ssp-rk2": (0.0, 0.5),  # Heun / SSP(2,2), CFL coefficient 1
    "ssp-rk3": (0.0, 0.75, 1.0 / 3.0),  # Shu–Osher SSP(3,3), CFL coefficient 1
}
POSITIVITY_CFL = 0.5  # τ a_max ≤ Δν/2 in every stage keeps q₁ ≥ 0 (Kurganov & Tadmor 2000, §3)
