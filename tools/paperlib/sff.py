"""The stress-force-fabric relation of 2D granular packings, in three forms, from the lab's
anisotropies (docs/fabric.md: a_c, a_n, a_t, a_l with their major directions theta, in the
normalisation E(theta) = (1 + a_c cos 2(theta - theta_c)) / 2 pi).

The second-order Fourier model of Rothenburg & Bathurst (1989, Geotechnique 39:601), with the
branch length's anisotropy added as the lab measures it:

    E(theta)    = (1 + a_c cos 2(theta - theta_c)) / 2 pi       contact normals
    f_n(theta)  = f0 (1 + a_n cos 2(theta - theta_n))            mean normal force
    f_t(theta)  = -f0 a_t sin 2(theta - theta_t)                 mean tangential force
    l(theta)    = l0 (1 + a_l cos 2(theta - theta_l))            mean branch length (along n)

gives sigma = m l0 f0 * integral of E l (f_n n n + f_t sym(t n)) d theta. With q/p the lab's
signed (syy - sxx) / (syy + sxx):

- first order (the products of the a's dropped): q/p = (a_c + a_n + a_t + a_l)_yy / 2, with
  (a)_yy = -a cos 2 theta (`qp_sff1`, the series' and fabric.json's qp_fabric);
- second order: the trace keeps its products, the deviator has none at second order (the
  integrals of three second harmonics over a period vanish):
      q/p = [(a_c + a_n + a_t + a_l)_yy / 2] / [1 + (A_c:A_n + A_c:A_l + A_n:A_l) / 2],
  A_i:A_j = a_i a_j cos 2(theta_i - theta_j) (`qp_sff2`); with the directions coaxial and no
  branch term this is (a_c + a_n + a_t) / (2 + a_c a_n), for disks the form before
  Rothenburg & Bathurst drop the product a_c a_n;
- the whole model (every product, to the third order: a_c a_n a_l and a_c a_l a_t in the
  deviator), by quadrature, exact for its trigonometric polynomials (`qp_sff3`).
Coaxial and along y the third form is
      [(a_c + a_n + a_t + a_l)/2 + (3 a_c a_n a_l + a_c a_l a_t)/8] / [1 + (a_c a_n + a_c a_l + a_n a_l)/2].
tests/python/test_sff.py checks the three against contacts drawn from these densities.
"""
import numpy as np

_N = 64  # quadrature points over [0, pi): exact for trigonometric polynomials of degree < 64


def along_y(a, theta_deg):
    return -np.asarray(a) * np.cos(np.radians(2 * np.asarray(theta_deg)))


def _cs(a, theta_deg):
    t = np.radians(2 * np.asarray(theta_deg, dtype=float))
    a = np.asarray(a, dtype=float)
    return a * np.cos(t), a * np.sin(t)


def first_order(d):
    return 0.5 * sum(along_y(d["a_" + k], d["theta_%s_deg" % k]) for k in "cntl")


def second_order(d):
    c, n, l = (_cs(d["a_" + k], d["theta_%s_deg" % k]) for k in "cnl")
    dot = lambda u, v: u[0] * v[0] + u[1] * v[1]  # noqa: E731
    return first_order(d) / (1 + 0.5 * (dot(c, n) + dot(c, l) + dot(n, l)))


def whole_model(d):
    th = (np.arange(_N) + 0.5) * np.pi / _N
    c2, s2 = np.cos(2 * th), np.sin(2 * th)
    def harmonic(k):
        al, be = _cs(d["a_" + k], d["theta_%s_deg" % k])
        return np.multiply.outer(al, c2) + np.multiply.outer(be, s2)
    E, L, Fn = 1 + harmonic("c"), 1 + harmonic("l"), 1 + harmonic("n")
    at, bt = _cs(d["a_t"], d["theta_t_deg"])
    # -a_t sin 2(theta - theta_t) = a_t sin 2theta_t cos 2theta - a_t cos 2theta_t sin 2theta
    Ft = np.multiply.outer(bt, c2) - np.multiply.outer(at, s2)
    # n n = ((1 + c) / 2, s / 2; s / 2, (1 - c) / 2), sym(t n) = (-s / 2, c / 2; c / 2, s / 2)
    trace = (E * L * Fn).mean(-1)
    yy_minus_xx = (E * L * (-Fn * c2 + Ft * s2)).mean(-1)
    return yy_minus_xx / trace


def forms(d):
    """(first order, second order, whole model) of a table or a row with the a_* and theta_*_deg"""
    return first_order(d), second_order(d), whole_model(d)
