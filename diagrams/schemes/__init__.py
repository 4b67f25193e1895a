"""Schemes registered by name: a scheme is one module, and adding one edits nothing else.

A scheme (:class:`Scheme`) declares its ``name``, the ``cars`` it fits, whether it drives the links
(``actuated``: the PMSM actuators and inner position loops; otherwise the links are held at the
trim as rigid brackets), the car output ports its controllers read (``measurements``), its design
recipe (``design``: a pure function of the loaded parameters, see :class:`DesignRequest`) and how it
joins a car's builder (``add``). The builders (:mod:`savgs_drake.diagrams.quarter_car`,
:mod:`savgs_drake.diagrams.full_car`) build the plant, the road, the drives and the logging, then
call ``scheme.add(rig, design)`` (through ``scheme.wire``, which holds it to its contract) with a
*rig* (:class:`savgs_drake.diagrams.rig.Rig`): the builder, the car, the trim, the measurements as
the controllers read them, the reference range, a logger. An actuated scheme returns the output
port of its link-angle references (one per corner, rad); the
others connect the link-rate inputs themselves (``rig.drive_link_rates``) and return None.

Where the registry finds schemes:

* every module of this package whose name does not start with ``_`` defines ``SCHEME``;
* every entry point of the group ``savgs_drake.schemes`` (a third party's package, or the README's
  "Writing your own scheme") names a :class:`Scheme`;
* :func:`register` adds one at run time (a notebook, a test).

``design_for(name, request)`` gives a scheme's design through the content-keyed disk cache
(:mod:`savgs_drake.synthesis.cache`): computed once, reused while no input changes.
"""

import dataclasses as dc
import importlib
import importlib.metadata
import pkgutil
import warnings
from collections.abc import Callable
from pathlib import Path

from savgs_drake.params import ParameterError

CARS = ("quarter", "full")
ENTRY_POINT_GROUP = "savgs_drake.schemes"


@dc.dataclass(frozen=True)
class DesignRequest:
    """What a design depends on besides the packaged model files: the car, the corner (quarter
    car: ``front``, ``rear`` or a corner YAML path) and an optional weights file ('' = the scheme's
    packaged one)."""

    car: str = "full"
    corner: str = "rear"
    weights: str = ""
    speed_kmh: float | None = None
    """The forward speed, for a scheme whose design depends on it (:attr:`Scheme.speed_dependent`,
    e.g. a wheelbase preview); None for the others (and their own default speed)."""

    def options(self) -> dict:
        out = {"car": self.car, "corner": str(self.corner), "weights": str(self.weights)}
        if self.speed_kmh is not None:
            out["speed_kmh"] = float(self.speed_kmh)
        return out


@dc.dataclass(frozen=True)
class Scheme:
    """One control scheme (module docstring)."""

    name: str
    cars: tuple
    summary: str
    """One line for ``--help`` and the README's table."""
    add: Callable
    """``add(rig, design) -> OutputPort | None``: wire the controllers into ``rig.builder``."""
    design: Callable | None = None
    """``design(request: DesignRequest) -> design`` (a picklable object), or None: no design."""
    actuated: bool = True
    measurements: tuple = ()
    """Full car: the car output ports the controllers read (a ``sensor-loss`` fault may name any
    of their entries); the quarter car's controllers read its ports directly."""
    design_type: type | tuple | None = None
    """What ``add`` accepts as a design (checked before building; None: anything)."""
    weights_file: str = ""
    """The packaged weights file (in ``systems/models``) its design uses when the request names
    none ('' = no weights); ``savgs-drake design`` reports it."""
    speed_dependent: bool = False
    """Its design depends on the forward speed: a simulation asks for it at the road's speed
    (:attr:`DesignRequest.speed_kmh`)."""
    robust: Callable | None = None
    """``robust(design, request: DesignRequest, uncertainty) -> RobustCase``: the design's closed
    loop with its uncertainty pulled out, for ``savgs-drake robust``
    (:mod:`savgs_drake.analysis.robust`; ``uncertainty`` an
    :class:`~savgs_drake.analysis.robust.UncertaintyRequest`); None: no mu analysis."""

    def fits(self, car: str) -> bool:
        return car in self.cars

    def wire(self, rig, design):
        """``add(rig, design)``, holding it to its contract: an actuated scheme returns its
        link-angle references (ValueError otherwise); the others return None."""
        references = self.add(rig, design)
        if self.actuated and references is None:
            raise ValueError(f"scheme {self.name!r} is actuated but its add() returned no link "
                             "references")
        return references

    def check_design(self, design):
        """ValueError unless ``design`` is what this scheme's ``add`` takes."""
        if self.design is None:
            return
        if design is None or (self.design_type is not None and not isinstance(design, self.design_type)):
            want = self.design_type.__name__ if isinstance(self.design_type, type) else "its design"
            raise ValueError(f"scheme = {self.name!r} needs design = {want} (its recipe: "
                             f"savgs_drake.diagrams.schemes.design_for({self.name!r}, ...)); got "
                             f"{type(design).__name__}")


_REGISTRY: dict[str, Scheme] = {}
_LOADED = False


def register(scheme: Scheme, *, replace: bool = False) -> Scheme:
    """Add ``scheme`` to the registry (ValueError if its name is taken, unless ``replace``)."""
    if not isinstance(scheme, Scheme):
        raise TypeError(f"scheme = {scheme!r} is not a savgs_drake.diagrams.schemes.Scheme")
    bad = [c for c in scheme.cars if c not in CARS]
    if bad or not scheme.cars:
        raise ValueError(f"scheme {scheme.name!r}: cars = {scheme.cars!r}; allowed: {list(CARS)}")
    if scheme.name in _REGISTRY and not replace and _REGISTRY[scheme.name] is not scheme:
        raise ValueError(f"scheme name {scheme.name!r} is already registered")
    _REGISTRY[scheme.name] = scheme
    return scheme


def _load():
    global _LOADED
    if _LOADED:
        return
    _LOADED = True
    for info in pkgutil.iter_modules([str(Path(__file__).parent)]):
        if not info.name.startswith("_"):
            register(importlib.import_module(f"{__name__}.{info.name}").SCHEME)
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        try:  # a broken plug-in is named and skipped: the shipped schemes still work
            obj = ep.load()
            register(getattr(obj, "SCHEME", obj))
        except Exception as err:  # noqa: BLE001 - whatever a third party's import raises
            warnings.warn(f"scheme entry point {ep.name!r} = {ep.value!r} ({ENTRY_POINT_GROUP}) was "
                          f"not registered: {type(err).__name__}: {err}", stacklevel=2)


def names(car: str | None = None) -> list:
    """The registered schemes' names (that fit ``car``, when given), shipped ones first."""
    _load()
    return [n for n, s in _REGISTRY.items() if car is None or s.fits(car)]


def get(name: str, car: str | None = None) -> Scheme:
    """The scheme ``name`` (ParameterError naming what is allowed, also if it does not fit ``car``)."""
    _load()
    allowed = names(car)
    if name not in allowed:
        where = f" for car = {car!r}" if car else ""
        raise ParameterError(f"scheme = {name!r} is not one of {allowed}{where}")
    return _REGISTRY[name]


def design_for(name: str, request: DesignRequest | None = None, *, use_cache: bool = True):
    """The design of scheme ``name`` for ``request`` as a
    :class:`savgs_drake.synthesis.cache.CachedDesign` (``.design``, ``.key``, ``.source``); a
    scheme without a design gives ``.design`` None."""
    from savgs_drake.synthesis.cache import CachedDesign, cached

    request = request or DesignRequest()
    scheme = get(name, request.car)
    if scheme.design is None:
        return CachedDesign(None, "", "none", 0.0)
    return cached(name, request.options(), lambda: scheme.design(request), use_cache=use_cache)
