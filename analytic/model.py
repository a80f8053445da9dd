"""The section model of the paper: two inclined cables and a rigid deck (section 2, eqs. 5-9).

All masses, the rotary inertia and the damping are per unit length of deck, so that the
parametric depth ``b`` is dimensionless.  SI units throughout: kg/m, kg m^2/m, m, rad, N s/m^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from analytic._validate import ParameterError, check_positive, check_real

G_STANDARD = 9.80665  # m/s^2


@dataclass(frozen=True)
class SectionModel:
    r"""Physical inputs of the plane-pendulum section model and its derived coefficients.

    The deck (mass ``M``, rotary inertia ``I`` about its centre C, width ``2 L2``, lateral
    damping ``C_L``) hangs from two massless inextensible strings of length ``L1`` inclined at
    ``theta0`` to the horizontal.  The crowd of ``N_p`` pedestrians of mass ``m_ps`` spread over
    a span ``L`` gives a mass per unit length :math:`m_p = N_p m_{ps} / L` and the lateral force
    of eq. (1), :math:`F_L = \lambda \alpha g m_p \cos\psi(t)`.

    With :math:`a = L_1/L_2`, :math:`c = \cot\theta_0 (1 + a\cos\theta_0)` and
    :math:`J = M L_1^2 \sin^2\theta_0 + I a^2 \cos^2\theta_0`, dividing eq. (5) by ``J`` gives
    eq. (6), :math:`\ddot\theta + \eta\dot\theta + [\varepsilon_1 + \varepsilon_2\cos\psi]\theta
    = \varepsilon_3 \cos\psi`, with (eq. 7)

    .. math::
        \eta = \frac{C_L L_1^2 \sin^2\theta_0}{2J},\quad
        \varepsilon_1 = \frac{M g L_1 \sin\theta_0 (1 + c\cot\theta_0)}{J},\quad
        \varepsilon_2 = \frac{\lambda\alpha g m_p L_1 \sin\theta_0\, c}{J},\quad
        \varepsilon_3 = \frac{\lambda\alpha g m_p L_1 \sin\theta_0}{J},

    and eq. (9): :math:`\omega^2 = \varepsilon_1`, :math:`b = \varepsilon_2/\varepsilon_1`.

    Erratum: the printed eq. (7) repeats the expression of :math:`\varepsilon_1` for
    :math:`\varepsilon_3`.  The forcing amplitude that eq. (5) actually gives, implemented here,
    is :math:`\varepsilon_3 = \lambda\alpha g m_p L_1\sin\theta_0 / J` (docs/model.md).

    Parameters
    ----------
    M : float
        Deck mass per unit length [kg/m], > 0.
    I : float
        Deck rotary inertia about C per unit length [kg m^2/m], >= 0.
    L1 : float
        Cable (string) length [m], > 0.
    L2 : float
        Half the deck width [m], > 0.
    theta0 : float
        Cable inclination to the horizontal at rest [rad], in (0, pi/2].
    C_L : float
        Lateral damping per unit length [N s/m^2], >= 0.
    N_p : float
        Number of pedestrians on the span, >= 0.
    m_ps : float
        Mass of one pedestrian [kg], > 0.
    L : float
        Span length over which the crowd is spread [m], > 0.
    alpha : float
        Lateral force as a fraction of body weight (dynamic load factor), >= 0.
    lam : float
        Share of pedestrians walking in step with the lateral force (lambda), in [0, 1].
    g : float
        Gravitational acceleration [m/s^2], > 0.

    Examples
    --------
    >>> m = SectionModel(M=2000.0, I=800.0, L1=1.2, L2=2.0, theta0=1.2, C_L=50.0,
    ...                  N_p=500, m_ps=70.0, L=144.0, alpha=0.04, lam=0.5)
    >>> round(m.b, 6) == round(m.eps2 / m.eps1, 6)
    True
    >>> round(m.crowd_size_for_b(m.b), 6)
    500.0
    """

    M: float
    I: float  # noqa: E741 - the paper's symbol
    L1: float
    L2: float
    theta0: float
    C_L: float
    N_p: float
    m_ps: float
    L: float
    alpha: float
    lam: float
    g: float = field(default=G_STANDARD)

    def __post_init__(self) -> None:
        check_positive("M", self.M)
        check_positive("I", self.I, allow_zero=True)
        check_positive("L1", self.L1)
        check_positive("L2", self.L2)
        check_real("theta0", self.theta0, lo=0.0, hi=math.pi / 2, lo_open=True)
        check_positive("C_L", self.C_L, allow_zero=True)
        check_positive("N_p", self.N_p, allow_zero=True)
        check_positive("m_ps", self.m_ps)
        check_positive("L", self.L)
        check_positive("alpha", self.alpha, allow_zero=True)
        check_real("lam", self.lam, lo=0.0, hi=1.0)
        check_positive("g", self.g)

    # -- geometry (eq. 5) -------------------------------------------------------------------
    @property
    def a(self) -> float:
        """Cable-to-half-width ratio a = L1/L2 (dimensionless)."""
        return self.L1 / self.L2

    @property
    def c(self) -> float:
        """c = cot(theta0) (1 + a cos(theta0)), the geometric coupling of the crowd force."""
        return _cot(self.theta0) * (1.0 + self.a * math.cos(self.theta0))

    @property
    def J(self) -> float:
        """Generalised inertia J = M L1^2 sin^2(theta0) + I a^2 cos^2(theta0) [kg m^2/m]."""
        s, co = math.sin(self.theta0), math.cos(self.theta0)
        return self.M * self.L1**2 * s**2 + self.I * self.a**2 * co**2

    @property
    def m_p(self) -> float:
        """Crowd mass per unit length m_p = N_p m_ps / L [kg/m]."""
        return self.N_p * self.m_ps / self.L

    # -- coefficients of eq. (6)/(7) and (8)/(9) --------------------------------------------
    @property
    def eta(self) -> float:
        """Damping coefficient eta = C_L L1^2 sin^2(theta0) / (2 J) [1/s] (eq. 7)."""
        return self.C_L * self.L1**2 * math.sin(self.theta0) ** 2 / (2.0 * self.J)

    @property
    def eps1(self) -> float:
        """Stiffness eps1 = M g L1 sin(theta0) (1 + c cot(theta0)) / J [1/s^2] (eq. 7)."""
        return self.M * self.g * self.L1 * math.sin(self.theta0) * self._stiff / self.J

    @property
    def eps2(self) -> float:
        """Parametric amplitude eps2 = lambda alpha g m_p L1 sin(theta0) c / J [1/s^2] (eq. 7)."""
        return self.eps3 * self.c

    @property
    def eps3(self) -> float:
        """Forcing amplitude eps3 = lambda alpha g m_p L1 sin(theta0) / J [rad/s^2].

        The corrected expression (erratum: the printed eq. 7 repeats eps1 here).
        """
        return self.lam * self.alpha * self.g * self.m_p * self.L1 * math.sin(self.theta0) / self.J

    @property
    def omega(self) -> float:
        """Lateral natural circular frequency omega = sqrt(eps1) [rad/s] (eq. 9)."""
        return math.sqrt(self.eps1)

    @property
    def b(self) -> float:
        """Parametric depth b = eps2/eps1 = lambda alpha m_p c / (M (1 + c cot theta0)) (eq. 9)."""
        return self.lam * self.alpha * self.m_p * self.c / (self.M * self._stiff)

    @property
    def _stiff(self) -> float:
        return 1.0 + self.c * _cot(self.theta0)

    # -- what a designer asks ---------------------------------------------------------------
    def crowd_size_for_b(self, b: float) -> float:
        """Number of pedestrians N_p at which the parametric depth reaches ``b``.

        Inverts eq. (9): N_p = b M (1 + c cot theta0) L / (lambda alpha m_ps c).  Infinite when
        the crowd cannot excite the deck parametrically (c = 0, lambda alpha = 0).
        """
        b = float(check_positive("b", b, allow_zero=True))
        per_person = self.lam * self.alpha * (self.m_ps / self.L) * self.c / (self.M * self._stiff)
        if per_person <= 0.0:
            return math.inf
        return b / per_person

    @property
    def lever_arm(self) -> float:
        """``L1 sin(theta0)`` [m]: the deck centre's lateral displacement per radian of ``th``."""
        return self.L1 * math.sin(self.theta0)

    def lateral_displacement(self, theta: float) -> float:
        """Lateral displacement of the deck centre [m] for a cable rotation theta [rad].

        To first order, x_C = L1 sin(theta0) theta (from the kinetic energy, eq. 3).
        """
        return self.lever_arm * theta

    def with_crowd(self, N_p: float) -> SectionModel:
        """The same bridge with ``N_p`` pedestrians."""
        from dataclasses import replace

        return replace(self, N_p=N_p)

    def coefficients(self) -> dict[str, float]:
        """The derived coefficients, for printing and JSON."""
        return {
            name: float(getattr(self, name))
            for name in ("eta", "omega", "b", "eps1", "eps2", "eps3", "a", "c", "J", "m_p")
        }


def _cot(x: float) -> float:
    if x <= 0.0:
        raise ParameterError(f"theta0 = {x!r} is outside the allowed range: must be in (0, pi/2]")
    return math.cos(x) / math.sin(x)
