"""Typed scenario specifications: what one run and the plant of a scenario are, validated once.

A run is a controller class with its settings (:class:`RunSpec`), the plant a plant class with its
settings and the model mismatch (:class:`PlantSpec`, :class:`Mismatch`). Both are frozen: a study
varies a run or the plant with ``spec.replace(field=value)``, which checks the new value with the
settings field's own check (:meth:`antibacklash.schema.Settings.replace`), and builds a fresh
controller or plant per run with ``spec.build(...)``. Their scenario tables (``[[runs]]``,
``[plant]``) are derived from the settings (:meth:`RunSpec.to_dict`, :meth:`PlantSpec.to_dict`:
the fields that differ from the defaults), so a written ``scenario.toml`` describes the specs
that ran and loads back to equal specs. The options of ``antibacklash plan`` for the scenario
(``[plan]``: reserve, torque-rate, unloading-rate and jerk bounds) are :class:`PlanOptions`.

Both are also read-only mappings of that table (``spec["type"]``, ``spec.get("antibacklash")``,
``dict(spec)``), the form runs and plants had as plain dictionaries.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from typing import Any

from .. import schema as sch
from ..control import CONTROLLERS
from ..control.base import Controller, ControllerSettings
from ..errors import ArgumentError, ConfigError, ScenarioError
from ..plants import PLANTS, Plant, PlantSettings
from ..robot import Robot

__all__ = ["DEFAULT_RESERVE", "Mismatch", "PlanOptions", "PlantSpec", "RunSpec"]

#: The robot parameters that ``Mismatch.mass_scale`` multiplies.
MASS_KEYS = ("platform_mass", "platform_inertia", "m1", "m2", "i1", "i2", "rotor_inertia")


class _TableView(Mapping):
    """A read-only mapping over ``to_dict()`` (the spec's scenario table)."""

    def to_dict(self) -> dict[str, Any]:  # pragma: no cover - defined by each spec
        raise NotImplementedError

    def __getitem__(self, key: str) -> Any:
        return self.to_dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.to_dict())

    def __len__(self) -> int:
        return len(self.to_dict())


def _check_class(spec: Any, field: str, base: type) -> None:
    """Check that ``spec.<field>`` is a subclass of ``base`` and ``spec.settings`` of its
    ``Settings`` (None: set to its defaults), for a spec's ``__post_init__``.

    Raises
    ------
    ArgumentError
        Another class, or settings of another class.
    """
    cls = getattr(spec, field)
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise ArgumentError(f"{field}: expected a {base.__name__} class, got {cls!r}")
    settings_class: type = getattr(cls, "Settings")  # noqa: B009 (every Controller and Plant has one)
    if spec.settings is None:
        object.__setattr__(spec, "settings", settings_class())
    elif type(spec.settings) is not settings_class:
        raise ArgumentError(f"settings: expected {settings_class.__name__} for "
                            f"{cls.__name__}, got {type(spec.settings).__name__}")


# ----------------------------------------------------------------------------------- one run
@dataclasses.dataclass(frozen=True, eq=False)
class RunSpec(_TableView):
    """One run of a scenario: a controller class and its validated settings.

    Parameters
    ----------
    controller : type of Controller
        A value of :data:`antibacklash.control.CONTROLLERS` (or another ``Controller``
        subclass).
    settings : Controller.Settings, optional
        Of ``controller.Settings`` (default: its defaults).

    Examples
    --------
    >>> from antibacklash.control import IDC
    >>> spec = RunSpec(IDC, IDC.Settings(antibacklash="optimal"))
    >>> spec.replace(kp=2e4).to_dict()
    {'type': 'idc', 'antibacklash': 'optimal', 'kp': [20000.0, 20000.0, 20000.0]}
    """

    controller: type[Controller]
    settings: ControllerSettings = None  # type: ignore[assignment]  # None: the defaults

    def __post_init__(self) -> None:
        _check_class(self, "controller", Controller)

    @classmethod
    def from_dict(cls, table: Mapping, *, path: str = "", error: type[ConfigError] = ScenarioError
                  ) -> RunSpec:
        """The run of a scenario table (``[controller]`` or one of ``[[runs]]``): ``type`` (a key
        of :data:`~antibacklash.control.CONTROLLERS`) and fields of that controller's settings.

        Parameters
        ----------
        table : mapping
            The run table.
        path : str
            Its key path, named in errors (``runs[1]``: ``runs[1].kp: expected ...``).
        error : type
            The ConfigError subclass raised.

        Returns
        -------
        RunSpec

        Raises
        ------
        ConfigError
            Of type ``error``: a missing or unknown ``type``, an unknown key, a bad value.
        """
        if not isinstance(table, Mapping):
            raise error(path or "<root>", "a table", table)
        key = sch.join(path, "type")
        if "type" not in table:
            raise error(key, "a controller type", message="missing key (idc, smc or gpc)")
        controller = CONTROLLERS[sch.choice(table["type"], key, tuple(CONTROLLERS), error=error)]
        settings = controller.Settings.from_dict(table, path=path, error=error, ignore=("type",))
        return cls(controller, settings)

    @property
    def name(self) -> str:
        """The controller's scenario name (``type``: ``"idc"``, ``"smc"``, ``"gpc"``)."""
        return self.controller.name

    def replace(self, **changes) -> RunSpec:
        """This run with some settings changed, each checked by its field's check
        (:meth:`~antibacklash.schema.Settings.replace`: a bad value or unknown field is a
        :class:`~antibacklash.errors.ConfigError` naming the field).

        Parameters
        ----------
        **changes
            Fields of ``controller.Settings``, e.g. ``lam=1e-10``, ``antibacklash="qp"``.

        Returns
        -------
        RunSpec
        """
        return RunSpec(self.controller, self.settings.replace(**changes))

    def build(self, model: Robot, **bounds) -> Controller:
        """A fresh controller of this run: ``controller(model, settings, **bounds)``.

        Parameters
        ----------
        model : Robot
            The controller's model.
        **bounds
            The drive bounds the controller takes (``rl``, ``lb``, ``ub``).

        Returns
        -------
        Controller
        """
        return self.controller(model, self.settings, **bounds)

    def to_dict(self) -> dict[str, Any]:
        """The run's scenario table: ``type``, ``antibacklash`` and every other setting that
        differs from its default (:meth:`~antibacklash.schema.Settings.changed`);
        :meth:`from_dict` turns it back into an equal spec.

        Returns
        -------
        dict
            Plain values (lists for per-axis gains).
        """
        changed = self.settings.changed()
        changed.pop("antibacklash", None)
        return {"type": self.name, "antibacklash": self.settings.antibacklash, **changed}

    def __hash__(self) -> int:
        return hash((self.controller, self.settings))

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v!r}" for k, v in self.to_dict().items() if k != "type")
        return f"RunSpec({self.controller.__name__}, {fields})"


# ------------------------------------------------------------------------------------ the plant
@dataclasses.dataclass(frozen=True, eq=False)
class Mismatch(sch.Settings):
    """How the plant's robot differs from the controller's model (``[plant.mismatch]``).

    ``mass_scale``: every mass and inertia of the plant's robot is the model's times this
    (``m_plant = mass_scale * m_model``; 1: no mismatch).
    """

    of = "plant mismatch"

    mass_scale: float = sch.setting(1.0, sch.positive,
                                    "plant masses and inertias / the model's (> 0; 1: none)")

    def apply(self, model: Robot) -> Robot:
        """The plant's robot: ``model`` with every mass and inertia (:data:`MASS_KEYS`) times
        ``mass_scale``; ``model`` itself without mismatch.

        Parameters
        ----------
        model : Robot

        Returns
        -------
        Robot
        """
        if not self.changed():
            return model
        return model.replace(**{k: self.mass_scale for k in MASS_KEYS})


@dataclasses.dataclass(frozen=True, eq=False)
class PlantSpec(_TableView):
    """The plant of a scenario: a plant class, its validated settings and the model mismatch.

    Parameters
    ----------
    plant : type of Plant
        A value of :data:`antibacklash.plants.PLANTS`.
    settings : Plant.Settings, optional
        Of ``plant.Settings`` (default: its defaults).
    mismatch : Mismatch, optional
        Default: none.
    """

    plant: type[Plant]
    settings: PlantSettings = None  # type: ignore[assignment]  # None: the defaults
    mismatch: Mismatch = dataclasses.field(default_factory=Mismatch)

    def __post_init__(self) -> None:
        _check_class(self, "plant", Plant)
        if not isinstance(self.mismatch, Mismatch):
            raise ArgumentError(f"mismatch: expected Mismatch, got {type(self.mismatch).__name__}")

    @classmethod
    def from_dict(cls, table: Mapping | None, *, path: str = "plant",
                  error: type[ConfigError] = ScenarioError) -> PlantSpec:
        """The plant of a ``[plant]`` table: ``type`` (a key of
        :data:`~antibacklash.plants.PLANTS`, default ``"rigid"``), ``max_step`` (s, into the
        plant's settings), ``[plant.mismatch]`` and the settings table ``[plant.<type>]``.

        Parameters
        ----------
        table : mapping or None
            The ``[plant]`` table (None: the default rigid plant).
        path : str
            Its key path, named in errors.
        error : type
            The ConfigError subclass raised.

        Returns
        -------
        PlantSpec
        """
        p = {} if table is None else table
        sch.check_keys(p, (), ("type", "max_step", "mismatch", *PLANTS), path=path, error=error)
        name = sch.choice(p.get("type", "rigid"), sch.join(path, "type"), tuple(PLANTS),
                          error=error)
        sub = {}
        if "max_step" in p:
            sub["max_step"] = sch.number(p["max_step"], sch.join(path, "max_step"),
                                         positive=True, error=error)
        mismatch = Mismatch.from_dict(p.get("mismatch"), path=sch.join(path, "mismatch"),
                                      error=error)
        for other in PLANTS:  # the settings table of the plant type
            if other in p:
                if other != name:
                    raise error(sch.join(path, other), f'plant.type = "{other}"',
                                message=f'{other} parameters need plant.type = "{other}"')
                if not isinstance(p[other], Mapping):
                    raise error(sch.join(path, other), "a table", p[other])
        plant = PLANTS[name]
        settings = plant.Settings.from_dict({**p.get(name, {}), **sub},
                                            path=sch.join(path, name), error=error)
        return cls(plant, settings, mismatch)

    @property
    def name(self) -> str:
        """The plant's scenario name (``type``: ``"rigid"``, ``"mixed"``, ``"backlash"``)."""
        return self.plant.name

    def replace(self, *, plant: type[Plant] | None = None, mismatch: Mismatch | None = None,
                **changes) -> PlantSpec:
        """This plant with another plant class, mismatch or settings fields.

        ``plant``: another class takes the settings fields the two classes share that differ
        from the old class's defaults (e.g. a given ``max_step``), its defaults for the rest;
        the same class keeps the settings. ``**changes``: fields of the (new) settings, each
        checked by its field's check (:meth:`~antibacklash.schema.Settings.replace`).

        Parameters
        ----------
        plant : type of Plant, optional
        mismatch : Mismatch, optional
        **changes
            Settings fields, e.g. ``play_arcmin=5.0``.

        Returns
        -------
        PlantSpec

        Examples
        --------
        >>> from antibacklash.plants import BacklashPlant
        >>> rigid = PlantSpec.from_dict({"type": "rigid", "max_step": 1e-4})
        >>> rigid.replace(plant=BacklashPlant, play_arcmin=5.0).to_dict()
        {'type': 'backlash', 'max_step': 0.0001, 'backlash': {'play_arcmin': 5.0}}
        """
        settings = self.settings
        if plant is not None and plant is not self.plant:
            shared = set(plant.Settings.keys())
            settings = plant.Settings(**{k: v for k, v in settings.changed().items()
                                         if k in shared})
        else:
            plant = self.plant
        if changes:
            settings = settings.replace(**changes)
        return PlantSpec(plant, settings, self.mismatch if mismatch is None else mismatch)

    def robot_for(self, model: Robot) -> Robot:
        """The plant's robot: the controller's ``model`` with the mismatch applied.

        Parameters
        ----------
        model : Robot

        Returns
        -------
        Robot
        """
        return self.mismatch.apply(model)

    def build(self, model: Robot) -> Plant:
        """A fresh plant for one run: ``plant(robot_for(model), settings)``.

        Parameters
        ----------
        model : Robot
            The controller's model (the mismatch makes the plant's robot from it).

        Returns
        -------
        Plant
        """
        return self.plant(self.robot_for(model), self.settings)

    def to_dict(self) -> dict[str, Any]:
        """The ``[plant]`` table: ``type``, ``max_step`` and ``[plant.mismatch]`` when they
        differ from the defaults, the other changed settings in ``[plant.<type>]``;
        :meth:`from_dict` turns it back into an equal spec.

        Returns
        -------
        dict
        """
        out: dict[str, Any] = {"type": self.name}
        changed = self.settings.changed()
        if "max_step" in changed:
            out["max_step"] = changed.pop("max_step")
        mismatch = self.mismatch.changed()
        if mismatch:
            out["mismatch"] = mismatch
        if changed:
            out[self.name] = changed
        return out

    def __hash__(self) -> int:
        return hash((self.plant, self.settings, self.mismatch))

    def __repr__(self) -> str:
        return f"PlantSpec({self.plant.__name__}, {self.to_dict()!r})"


# -------------------------------------------------------------------------------- the plan
#: The fraction of every drive box the planned laws keep free for feedback unless told otherwise.
DEFAULT_RESERVE = 0.05


def _reserve(value, key: str):
    """A reserve: a fraction in [0, 1) or ``"auto"``."""
    expected = "a fraction in [0, 1) or \"auto\""
    if isinstance(value, str):
        if value.strip().lower() == "auto":
            return "auto"
        raise ConfigError(key, expected, value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(key, expected, value)
    fraction = sch.number(value, key, nonnegative=True)
    if fraction >= 1.0:
        raise ConfigError(key, expected, value)
    return fraction


@dataclasses.dataclass(frozen=True, eq=False)
class PlanOptions(sch.Settings):
    r"""The options of ``antibacklash plan`` that belong to a scenario (its ``[plan]`` table):
    how much of every drive box the planned laws leave to the feedback and the bounds of the
    smooth time-optimal law (:func:`antibacklash.studies.plan.plan`,
    :func:`~antibacklash.studies.plan.smooth_limits`). The command line's ``--reserve``,
    ``--rate``, ``--unload-rate`` and ``--jerk`` override them.

    ``reserve`` shrinks the box ``[lo_i, hi_i]`` of drive i to
    ``[lo_i + reserve h_i, hi_i - reserve h_i]``, ``h_i = (hi_i - lo_i) / 2``; ``"auto"``: the
    smallest reserve with which the closed-loop IDC and SMC runs with antibacklash keep signs and
    limits (searched for the smooth law). ``rate``: ``|du_i/dt| <= rate`` (N m/s, N/s for a
    prismatic drive; None: a drive's limits' range in 5 control periods); ``unload_rate``: the
    bound on ``|du_i/dt|`` toward the sign bound (N m/s; None: the rate that keeps the gear
    engaged, at most the continuity method's); ``jerk``: ``|dddot y| <= jerk`` along the path
    (m/s^3; None: no bound).
    """

    of = "plan"

    reserve: float | str = sch.setting(
        DEFAULT_RESERVE, _reserve,
        "fraction of every drive box kept free for feedback, [0, 1), or \"auto\"")
    rate: float | None = sch.setting(
        None, sch.optional(sch.positive),
        "torque-rate bound of the smooth time-optimal law, N m/s (N/s for prismatic drives)")
    unload_rate: float | None = sch.setting(
        None, sch.optional(sch.positive),
        "bound on a drive's rate toward its sign bound, N m/s (N/s for prismatic drives)")
    jerk: float | None = sch.setting(
        None, sch.optional(sch.positive), "path-jerk bound of the smooth time-optimal law, m/s^3")
