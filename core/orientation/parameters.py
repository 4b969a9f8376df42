"""Parameters that several orientation methods take, declared once.

Every method takes roll (:data:`ROLL`) and, but for ``frenet``, banking
(:data:`BANK`); :data:`COMMON` is both, in the order :meth:`Orientation.to_text`
writes them.  A method's own parameters are declared in its module, beside its
registration.

Numbers are declared as :class:`Number`: text such as ``inf`` reads as a number and
:class:`~.spec.Orientation` refuses it with the message it gives for any non-finite
value, however the value arrived (text, the API, a TOML file).
"""

from __future__ import annotations

from typing import Any

from ..registry import Parameter


class Number(Parameter):
    """A float parameter whose range :class:`~.spec.Orientation` checks.

    Text that is no number at all is refused here, as by :class:`Parameter`;
    ``inf`` and ``nan`` pass to the orientation's own checks.
    """

    def convert(self, text: str, where: str) -> Any:
        """The number written in ``text``; ``where`` prefixes the message if it is none."""
        try:
            return float(text)
        except ValueError:
            return super().convert(text, where)


ROLL: tuple[Parameter, ...] = (
    Number("roll", float, "constant roll about forward, degrees (right-handed about forward)"),
    Parameter("roll_by", str, "where roll keys are: 'time' or 'distance' (normalised)"),
    Parameter("tilt", bool, "add the path curve's own tilt as roll (default: yes for 'tangent' only)"),
)

BANK: tuple[Parameter, ...] = (
    Number("bank", float, "bank scale: 1 banks into turns by atan(v² κ / g), negative away, 0 off"),
    Number("bank_limit", float, "largest bank angle, degrees, in (0, 90]"),
    Number("bank_smooth", float, "Gaussian smoothing of the bank angle, standard deviation in frames"),
    Number("bank_rate", float, "fastest the bank may roll, degrees per second (default 90, 0: no limit)"),
    Number("gravity", float, "g in scene units per second squared (9.81 for metres)"),
)

#: Roll then banking: what ``tangent``, ``fixed-up``, ``rmf``, cameras and keys take.
COMMON: tuple[Parameter, ...] = ROLL + BANK

#: Cameras (``look-at``, ``look-ahead``): warn when the centre of interest comes this close.
NEAR = Number("near", float, "warn when the centre of interest comes closer (default 2 % of the path length)")
