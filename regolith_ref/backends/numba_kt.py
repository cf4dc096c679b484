"""The KT operator (``kt``, ``stencils``, ``balanced``) and the SSP stage (``stepper``) compiled
with Numba, one cell or face at a time.

Nothing of the scheme is written here: its pointwise rules (limiters, face values, central flux,
stretching and k, face-by-face rest, the well-balanced and mixture faces, the stage with its
friction clamp) are ``_generated/scheme_numba.py``, emitted from derivation/scheme.py beside the
NumPy form ``kt`` calls, and the model's formulas are ``_generated/kernels_numba.py`` (the NumPy
kernels' own syntax trees, derivation/codegen/numba_emitter.py), each the ``<kernel>_switched``
or ``<kernel>_loop`` one, specialised to the switched-off terms numbered ``variant``
(``kernels_numba.COMBINATIONS``, chosen per row group by the stepper, the same choice
``Grid.switched_off`` makes for NumPy). What is here is the loop structure: each ``ahead``/``behind``
of the NumPy form an index j ± 1 on the periodic grid, the period's ends peeled. The loops run row
by row (rows never mix) and pass by pass: cells (velocity, the earth-pressure factor, the cell
terms, the slopes), faces (reconstruction, face kernels, species, central fluxes, resting-face
rules), cells (the tendencies). The resting-face rule is applied at the faces beside a resting
cell only: elsewhere it leaves the central flux as it is, so this equals ``kt``'s applying it
everywhere once any cell rests.
"""
import numpy as np

from regolith_ref._generated.kernels_numba import (_maximum, cell_velocity, compiled, depth_from_mass,
                                                   equipotential_constant, equipotential_depth_parts, mass_from_depth,
                                                   momentum_from_velocity)
from regolith_ref._generated.kernels_numba import cell_terms_loop, face_state_loop, momentum_tendency_loop
from regolith_ref._generated.kernels_numba import cell_terms_switched as cell_terms
from regolith_ref._generated.kernels_numba import face_state_switched as face_state
from regolith_ref._generated.kernels_numba import flux_pressure_m_switched as flux_pressure_m
from regolith_ref._generated.scheme_numba import (balanced_faces, balanced_source, cell_stretching, central_flux, drift,
                                                  earth_pressure, euler_mass, euler_momentum, excess_speed,
                                                  face_bound, face_drive, face_fractions, face_rule, face_stretching,
                                                  face_values, flux_difference, holds, level_face, level_slope,
                                                  limited_slope, momentum_balance, moving_difference, pressure_drive, resting_flux,
                                                  resting_momentum_flux, small_fraction, species, stage_mass,
                                                  stage_momentum, stage_small, wet_part)

LIMITERS = {"minmod": 0, "mc": 1, "none": 2}


@compiled
def _right(j, n):
    """j + 1 on the periodic grid (without an integer division)."""
    return j + 1 if j + 1 < n else 0


@compiled
def _largest(a):
    """The running ``_maximum`` of ``a`` from −∞ (NaN propagated), in eight running maxima so that
    they pipeline: the same value, for only a tie of zeros could tell them apart (a +0 and a −0,
    whichever comes last), and then it is taken in order."""
    n = a.shape[0]
    r0 = r1 = r2 = r3 = r4 = r5 = r6 = r7 = -np.inf
    j = 0
    while j + 8 <= n:
        r0, r1, r2, r3 = _maximum(r0, a[j]), _maximum(r1, a[j + 1]), _maximum(r2, a[j + 2]), _maximum(r3, a[j + 3])
        r4, r5, r6, r7 = _maximum(r4, a[j + 4]), _maximum(r5, a[j + 5]), _maximum(r6, a[j + 6]), _maximum(r7, a[j + 7])
        j += 8
    largest = _maximum(_maximum(_maximum(r0, r1), _maximum(r2, r3)), _maximum(_maximum(r4, r5), _maximum(r6, r7)))
    while j < n:
        largest = _maximum(largest, a[j])
        j += 1
    if largest != 0.0:
        return largest
    largest = -np.inf
    for j in range(n):
        largest = _maximum(largest, a[j])
    return largest


@compiled
def _slopes(q, theta, central, out):
    """``stencils.slopes``: the scheme's ``limited_slope`` of every cell; the two cells at the
    period's ends peeled."""
    n = q.shape[0]
    out[0] = limited_slope(q[0] - q[n - 1], q[1] - q[0], theta, central)
    for j in range(1, n - 1):
        out[j] = limited_slope(q[j] - q[j - 1], q[j + 1] - q[j], theta, central)
    out[n - 1] = limited_slope(q[n - 1] - q[n - 2], q[0] - q[n - 1], theta, central)


@compiled
def _faces(w, slope, left, right):
    """``stencils.faces``: the scheme's ``face_values`` at every face j + ½, from the left cell j
    and the right cell j + 1 (the last face's right cell is cell 0)."""
    n = w.shape[0]
    for j in range(n - 1):
        left[j], right[j] = face_values(w[j], slope[j])[0], face_values(w[j + 1], slope[j + 1])[1]
    left[n - 1], right[n - 1] = face_values(w[n - 1], slope[n - 1])[0], face_values(w[0], slope[0])[1]


@compiled
def _divergence(H_in, H_out, dnu, out):
    """The scheme's ``flux_difference`` of every cell: H_in at j − ½ minus H_out at j + ½, over Δν."""
    n = H_in.shape[0]
    out[0] = flux_difference(H_in[n - 1], H_out[0], dnu)
    for j in range(1, n):
        out[j] = flux_difference(H_in[j - 1], H_out[j], dnu)


@compiled
def _stretching(u, m, cell, face, dnu):
    """``kt.stretching``: Δν ∂ū₂/∂ν of the moving layer at every cell and face (the scheme's
    ``moving_difference``, ``cell_stretching``, ``face_stretching``)."""
    n = u.shape[0]
    u_max = 0.0
    for j in range(n):
        u_max = max(u_max, abs(u[j]))
    tolerance = drift(dnu, u_max)
    for j in range(n):  # each face's difference, kept in face
        jr = _right(j, n)
        face[j] = moving_difference(u[j], u[jr], m[j] != 0.0, m[jr] != 0.0, tolerance)
    cell[0] = cell_stretching(face[0], face[n - 1])
    for j in range(1, n):
        cell[j] = cell_stretching(face[j], face[j - 1])
    for j in range(n):
        jr = _right(j, n)
        face[j] = face_stretching(face[j], m[j] != 0.0, m[jr] != 0.0, cell[j], cell[jr])


@compiled
def _face_fractions(phi, d_phi, q1_left, q1_right, phi_minus, phi_plus):
    """``scheme.face_fractions`` of each cell from its face masses q₁^∓ (q1_right[j − 1], q1_left[j])."""
    n = phi.shape[0]
    phi_minus[0], phi_plus[0] = face_fractions(phi[0], d_phi[0], q1_right[n - 1], q1_left[0])
    for j in range(1, n):
        phi_minus[j], phi_plus[j] = face_fractions(phi[j], d_phi[j], q1_right[j - 1], q1_left[j])


# The operator's workspace (``workspace``): one row of N values per name, reused by every row and call.
(_V, _S, _K_CELL, _DU_CELL, _DU_FACE, _SLOPE1, _SLOPE2, _Q1_L, _Q1_R, _M_L, _M_R, _K_FACE, _V_L, _MF_L, _F1_L, _F2_L,
 _P_L, _A_L, _V_R, _MF_R, _F1_R, _F2_R, _P_R, _A_R, _A, _H1, _H2_OUT, _H2_IN, _H3, _C, _DC, _EXCESS, _EQ_PLUS,
 _EQ_MINUS, _PHI, _D_PHI, _PHI_MINUS, _PHI_PLUS, _Q3_L, _Q3_R, _F3_L, _F3_R, _L2, _USE, WORKSPACE) = range(45)


def workspace(cells):
    """The scratch rows ``tendencies`` writes (``WORKSPACE`` × N), made once by its caller."""
    return np.zeros((WORKSPACE, cells))


# The grid's rows the operator reads, in the order of ``grid_pool``'s index: the cell
# coefficients, the face ones, g, and the well-balanced option's (W, W at faces, P).
GRID_ROWS = ("inv_sqrt_g", "alpha_g2", "sqrt_g_b1", "sqrt_g_b2", "c_beta", "c_beta_p",
             "inv_g_face", "alpha_g2_face", "sqrt_g_b1_face", "c_p_face", "sqrt_g_face", "g_face", "g")
EQUILIBRIUM_ROWS = ("eq_W", "eq_W_face", "eq_P")


def grid_pool(grid, scenes):
    """(pool, index): each distinct row of the grid's ``GRID_ROWS`` (and ``EQUILIBRIUM_ROWS``
    where the grid has them) once in ``pool`` (P × N), and ``index[k, b]`` the row of name k of
    scene b. A batch's scenes share most rows (those of the body's geometry), and a shared row
    stays in cache from one scene to the next instead of each scene streaming its own copy."""
    names = GRID_ROWS + (EQUILIBRIUM_ROWS if grid.eq_W is not None else ())
    rows, seen = [], {}
    index = np.empty((len(names), scenes), np.int64)
    for k, name in enumerate(names):
        values = np.broadcast_to(getattr(grid, name), (scenes, grid.cells))
        for b in range(scenes):
            row = np.ascontiguousarray(values[b], float)
            index[k, b] = seen.setdefault(row.tobytes(), len(rows))
            if index[k, b] == len(rows):
                rows.append(row)
    return np.ascontiguousarray(np.stack(rows)), index


@compiled
def tendencies(variant, rows, q1, m, q3, source, grid, numerics, out, out_speed, work):
    """``kt.tendencies`` of the scenes ``rows``, with the kernels specialised to the switches off
    numbered ``variant`` (``kernels_numba.COMBINATIONS``): writes (L₁, R, f, ū₂, ψ, L₃)
    into ``out`` (6, B, N) and the largest local speed into ``out_speed`` (B,). ``grid`` = (pool,
    index, constants, q1_tol, eta): the rows of ``grid_pool`` (``GRID_ROWS``, then the
    well-balanced option's ``EQUILIBRIUM_ROWS``), ``constants`` = (ε, ω, tan δ, k_act, k_pass)
    per scene; ``numerics`` = (Δν, limiter, θ, velocity variables, k varies); ``q3`` and
    ``source`` of zero rows where there are none; ``work``: the ``workspace``.

    Pass by pass, so that the kernels' loops (``<kernel>_loop``: cell terms, both sides of every
    face, the momentum tendency) and the central fluxes are straight-line loops over j, without
    the switch choice, the periodic index or the resting-face rules inside: those rules are a
    fix-up pass over the faces beside a resting cell, the speed maximum a pass of its own."""
    mixture = q3.shape[0] > 0
    for b in rows:
        out_speed[b] = row_tendencies(variant, b, q1, m, q3, source, grid, numerics, out[0, b], out[1, b], out[2, b],
                                      out[3, b], out[4, b], out[5 if mixture else 0, b], work)


@compiled
def row_tendencies(variant, b, q1, m, q3, source, grid, numerics, L1, R, friction, u, psi, L3, work):
    """``tendencies`` of the scene ``b`` into the rows (L₁, R, f, ū₂, ψ, L₃) of N, wherever they
    are (L₃ not written without a mixture); returns its largest local speed."""
    pool, index, constants, q1_tol, eta = grid
    dnu, limiter, theta, velocity, k_varies = numerics
    n = q1.shape[1]
    mixture = q3.shape[0] > 0
    equilibrium = index.shape[0] > len(GRID_ROWS)
    slope_theta, central = 2.0 if limiter == 1 else theta, limiter == 2
    v, S, k_cell, du_cell, du_face = work[_V], work[_S], work[_K_CELL], work[_DU_CELL], work[_DU_FACE]
    slope1, slope2, q1_l, q1_r, m_l, m_r = work[_SLOPE1], work[_SLOPE2], work[_Q1_L], work[_Q1_R], work[_M_L], work[_M_R]
    k_face, a_face, H1, H2_out, H2_in, H3 = work[_K_FACE], work[_A], work[_H1], work[_H2_OUT], work[_H2_IN], work[_H3]
    v_l, mf_l, f1_l, f2_l, p_l, a_l = work[_V_L], work[_MF_L], work[_F1_L], work[_F2_L], work[_P_L], work[_A_L]
    v_r, mf_r, f1_r, f2_r, p_r, a_r = work[_V_R], work[_MF_R], work[_F1_R], work[_F2_R], work[_P_R], work[_A_R]
    C, dC, excess, eq_plus, eq_minus, use = work[_C], work[_DC], work[_EXCESS], work[_EQ_PLUS], work[_EQ_MINUS], work[_USE]
    phi, d_phi, phi_minus, phi_plus = work[_PHI], work[_D_PHI], work[_PHI_MINUS], work[_PHI_PLUS]
    q3_l, q3_r, f3_l, f3_r, L2 = work[_Q3_L], work[_Q3_R], work[_F3_L], work[_F3_R], work[_L2]
    eps, omega, tan_delta = constants[b, 0], constants[b, 1], constants[b, 2]
    k_active, k_passive = constants[b, 3], constants[b, 4]
    tol = q1_tol[b]
    q1b, mb = q1[b], m[b]
    inv_sqrt_g, alpha_g2, sqrt_g_b1 = pool[index[0, b]], pool[index[1, b]], pool[index[2, b]]
    sqrt_g_b2, c_beta, c_beta_p = pool[index[3, b]], pool[index[4, b]], pool[index[5, b]]
    inv_g_face, alpha_g2_face, sqrt_g_b1_face = pool[index[6, b]], pool[index[7, b]], pool[index[8, b]]
    c_p_face, sqrt_g_face, g_face, g = pool[index[9, b]], pool[index[10, b]], pool[index[11, b]], pool[index[12, b]]
    eq_W, eq_W_face, eq_P = (pool[index[13, b]], pool[index[14, b]], pool[index[15, b]]) if equilibrium else (g, g, g)
    for j in range(n):
        u[j], v[j] = cell_velocity(q1b[j], mb[j], inv_sqrt_g[j], tol)
    if k_varies:
        _stretching(u, mb, du_cell, du_face, dnu)
        for j in range(n):
            k_cell[j] = earth_pressure(du_cell[j], k_active, k_passive)
            k_face[j] = earth_pressure(du_face[j], k_active, k_passive)
    else:
        k_cell[:] = k_active
        k_face[:] = k_active
    cell_terms_loop(variant, q1b, mb, v, alpha_g2, sqrt_g_b1, sqrt_g_b2, c_beta, c_beta_p, eps, omega,
                    k_cell, tan_delta, psi, S, friction)
    # reconstruction (``kt._reconstruct``): q₁ and m, or q₁ and ū₂ (TVD in the face velocity)
    _slopes(q1b, slope_theta, central, slope1)
    _slopes(u if velocity else mb, slope_theta, central, slope2)
    _faces(q1b, slope1, q1_l, q1_r)
    _faces(u if velocity else mb, slope2, m_l, m_r)
    if velocity or limiter == 2:
        for j in range(n):
            q1_l[j], q1_r[j] = _maximum(q1_l[j], 0.0), _maximum(q1_r[j], 0.0)
    if velocity:
        for j in range(n):
            m_l[j] = momentum_from_velocity(q1_l[j], m_l[j], sqrt_g_face[j])
            m_r[j] = momentum_from_velocity(q1_r[j], m_r[j], sqrt_g_face[j])
    if equilibrium:  # ``balanced.face_masses``: q₁ through the equipotential constant C
        for j in range(n):
            C[j] = equipotential_constant(depth_from_mass(q1b[j], g[j]), eq_W[j], eq_P[j])
        _slopes(C, slope_theta, central, dC)
        for j in range(n):
            d = level_slope(dC[j], C[j])
            plus = mass_from_depth(equipotential_depth_parts(C[j] + 0.5 * d, eq_W_face[j], eq_P[j]), g_face[j])
            minus = mass_from_depth(equipotential_depth_parts(C[j] - 0.5 * d, eq_W_face[j - 1], eq_P[j]),
                                    g_face[j - 1])
            eq_plus[j], eq_minus[j], balanced, excess[j] = balanced_faces(q1b[j], plus, minus, slope1[j], tol)
            use[j] = 1.0 if balanced else 0.0
        for j in range(n):
            q1_l[j], q1_r[j] = _maximum(eq_plus[j], 0.0), _maximum(eq_minus[_right(j, n)], 0.0)
    if mixture:
        q3b = q3[b]
        for j in range(n):
            phi[j] = small_fraction(q1b[j], q3b[j])
        _slopes(phi, slope_theta, central, d_phi)
        _face_fractions(phi, d_phi, q1_l, q1_r, phi_minus, phi_plus)
    if limiter == 2:  # unlimited slopes: a face between two resting cells is at rest (``kt._face_fluxes``)
        for j in range(n):
            if mb[j] == 0.0 and mb[_right(j, n)] == 0.0:
                m_l[j], m_r[j] = 0.0, 0.0
    face_state_loop(variant, q1_l, m_l, inv_g_face, alpha_g2_face, sqrt_g_b1_face, c_p_face, eps, omega, k_face, tol,
                    v_l, mf_l, f1_l, f2_l, p_l, a_l)
    face_state_loop(variant, q1_r, m_r, inv_g_face, alpha_g2_face, sqrt_g_b1_face, c_p_face, eps, omega, k_face, tol,
                    v_r, mf_r, f1_r, f2_r, p_r, a_r)
    # the central fluxes (``stencils.central_flux``), every face alike
    if mixture:
        for j in range(n):
            jr = _right(j, n)
            q3_l[j], f3_l[j], s_l = species(phi_plus[j], q1_l[j], f1_l[j], v_l[j] * inv_g_face[j], eta[b])
            q3_r[j], f3_r[j], s_r = species(phi_minus[jr], q1_r[j], f1_r[j], v_r[j] * inv_g_face[j], eta[b])
            a = _maximum(_maximum(a_l[j], a_r[j]), _maximum(s_l, s_r))
            a_face[j] = a
            H3[j] = central_flux(f3_l[j], f3_r[j], q3_l[j], q3_r[j], a)
    else:
        for j in range(n):
            a_face[j] = _maximum(a_l[j], a_r[j])
    for j in range(n):
        a = a_face[j]
        H1[j] = central_flux(f1_l[j], f1_r[j], q1_l[j], q1_r[j], a)
        flux2 = central_flux(f2_l[j], f2_r[j], mf_l[j], mf_r[j], a)
        H2_out[j], H2_in[j] = flux2, flux2
    speed = _largest(a_face)
    _resting_faces(n, mb, q1b, tol, psi, S, friction, k_cell, g, eps, variant, dnu, equilibrium, mixture, use, C,
                   f1_l, f1_r, f2_l, f2_r, p_l, p_r, f3_l, f3_r, H1, H2_out, H2_in, H3)
    if equilibrium:
        fastest = -np.inf
        for j in range(n):
            fastest = _maximum(fastest, excess_speed(excess[j], a_face[j - 1], a_face[j]))
        speed = _maximum(speed, fastest)
    if equilibrium:  # ``balanced.source_at_rest``: the cell's own equilibrium pressures
        for j in range(n):
            if use[j] == 0.0:
                continue
            q1_plus = mass_from_depth(equipotential_depth_parts(C[j], eq_W_face[j], eq_P[j]), g_face[j])
            q1_minus = mass_from_depth(equipotential_depth_parts(C[j], eq_W_face[j - 1], eq_P[j]), g_face[j - 1])
            p_plus = face_state(variant, _maximum(q1_plus, 0.0), 0.0, inv_g_face[j], alpha_g2_face[j], sqrt_g_b1_face[j],
                                c_p_face[j], eps, omega, 1.0, tol)[4]
            p_minus = face_state(variant, _maximum(q1_minus, 0.0), 0.0, inv_g_face[j - 1], alpha_g2_face[j - 1],
                                 sqrt_g_b1_face[j - 1], c_p_face[j - 1], eps, omega, 1.0, tol)[4]
            s_rest = cell_terms(variant, q1b[j], 0.0, 0.0, alpha_g2[j], sqrt_g_b1[j], sqrt_g_b2[j], c_beta[j],
                                c_beta_p[j], eps, omega, 1.0, tan_delta)[1]
            S[j] = balanced_source(S[j], s_rest, p_plus, p_minus, dnu, True)
    _divergence(H1, H1, dnu, L1)
    L2[0] = momentum_balance(H2_in[n - 1], H2_out[0], dnu, S[0])
    for j in range(1, n):
        L2[j] = momentum_balance(H2_in[j - 1], H2_out[j], dnu, S[j])
    if source.shape[1] > 0:
        for j in range(n):
            L1[j] = L1[j] + source[0, b, j]
            L2[j] = L2[j] + source[1, b, j]
    if mixture:
        _divergence(H3, H3, dnu, L3)
        if source.shape[0] > 2:
            for j in range(n):
                L3[j] = L3[j] + source[2, b, j]
    momentum_tendency_loop(variant, L1, L2, q1b, eps, omega, R)
    return speed


@compiled
def _resting_faces(n, mb, q1b, tol, psi, S, friction, k_cell, g, eps, variant, dnu, equilibrium, mixture, use, C,
                   f1_l, f1_r, f2_l, f2_r, p_l, p_r, f3_l, f3_r, H1, H2_out, H2_in, H3):
    """``kt._resting_faces`` with ``kt.holding_faces`` (the scheme's ``face_rule``, ``holds``,
    ``level_face``, ``resting_flux``, ``resting_momentum_flux``) at the faces beside a resting
    cell: a fix-up of the central fluxes (H₁, H₂ out, H₂ in, H₃) there. Elsewhere the rule keeps
    the central flux, so the faces between two moving cells are skipped."""
    for j in range(n):
        jr = _right(j, n)
        rest_l, rest_r = mb[j] == 0.0, mb[jr] == 0.0
        if not (rest_l or rest_r):
            continue
        dry_l, dry_r = q1b[j] < tol, q1b[jr] < tol
        pl = flux_pressure_m(variant, wet_part(q1b[j], dry_l), g[j], psi[j], eps, k_cell[j])
        pr = flux_pressure_m(variant, wet_part(q1b[jr], dry_r), g[jr], psi[jr], eps, k_cell[jr])
        drive = face_drive(pressure_drive(pl, pr, dnu), wet_part(S[j], dry_l), wet_part(S[jr], dry_r))
        holding = holds(drive, face_bound(wet_part(friction[j], dry_l), wet_part(friction[jr], dry_r)))
        if equilibrium:  # ``balanced.level_faces``: held by the balance, not by friction
            holding = holding or level_face(C[j], C[jr], use[j] != 0.0, use[jr] != 0.0, dry_l, dry_r)
        closed, into_l, into_r = face_rule(rest_l, rest_r, dry_l, dry_r, f1_l[j], f1_r[j], holding)
        H1[j] = resting_flux(closed, into_l, into_r, f1_l[j], f1_r[j], H1[j])
        H2_out[j], H2_in[j] = resting_momentum_flux(closed, into_l, into_r, f2_l[j], f2_r[j], H2_out[j], p_l[j], p_r[j])
        if mixture:
            H3[j] = resting_flux(closed, into_l, into_r, f3_l[j], f3_r[j], H3[j])


@compiled
def stage(a, rows, q1_0, m_0, q3_0, q1, m, q3, L1, R, friction, L3, tau, q1_tol, out_q1, out_m, out_q3):
    """One SSP stage of ``Stepper._block_stages`` in the scenes ``rows``: the Euler sub-step, the
    friction clamp (``friction.clamp``), the Shu–Osher combination, the dry cells' momentum set to
    0. Cell by cell, so ``out`` may be the current stage's arrays (not the start's)."""
    mixture = q3.shape[0] > 0
    for b in rows:
        row_stage(a, b, q1_0, m_0, q3_0, q1, m, q3, L1[b], R[b], friction[b], L3[b] if mixture else L1[b], tau, q1_tol,
                  out_q1, out_m, out_q3)


@compiled
def row_stage(a, b, q1_0, m_0, q3_0, q1, m, q3, L1, R, friction, L3, tau, q1_tol, out_q1, out_m, out_q3):
    """``stage`` of the scene ``b`` with its tendencies' rows (L₁, R, f, L₃) of N, wherever they are."""
    n = q1.shape[1]
    mixture = q3.shape[0] > 0
    t, dry = tau[b], q1_tol[b]
    for j in range(n):
        q1_new = stage_mass(a, q1_0[b, j], euler_mass(q1[b, j], L1[j], t))
        m_new = stage_momentum(a, m_0[b, j], euler_momentum(m[b, j], R[j], friction[j], t), q1_new, dry)
        out_q1[b, j], out_m[b, j] = q1_new, m_new
        if mixture:
            out_q3[b, j] = stage_small(a, q3_0[b, j], q3[b, j], L3[j], t)
