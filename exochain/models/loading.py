"""`load_model`: a builtin model, a URDF or xacro file, or a URDF string, as a `Chain`."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from exochain.chain import Chain
from exochain.errors import ModelError, ParameterError
from exochain.models import _resources, _xacro
from exochain.models.extensions import parse_extensions

# Arguments of the builtin models that must be positive, or non-negative, numbers.
_POSITIVE = ("m1", "m2", "l1", "l2", "m_exo1", "m_exo2")
_NON_NEGATIVE = (
    "m0",
    "J",
    "carriage_mass",
    "c_x",
    "c_y",
    "c_phi",
    "k0",
    "k1",
    "k2",
    "k_x",
    "k_y",
    "k_phi",
    "k_exo1",
    "k_exo2",
    "c_strap1",
    "c_strap2",
    "d_strap1",
    "d_strap2",
)
_FRACTIONS = (
    "com1",
    "com2",
    "gyr1",
    "gyr2",
    "gyr_long",
    "com_exo1",
    "com_exo2",
    "gyr_exo1",
    "gyr_exo2",
)
_CHOICES = {"link_damping": ("absolute", "relative"), "attach": ("joints", "rigid")}


def load_model(
    source: str | Path,
    *,
    g: float = 9.81,
    package_dirs: tuple[str | Path, ...] = (),
    **params: object,
) -> Chain:
    """Load a kinematic chain.

    Args:
        source: A builtin name (``"model1"``, ``"model2"``, ``"model3"``), a ``.urdf`` path, a
            ``.urdf.xacro`` / ``.xacro`` path, or a URDF document as a string.
        g: Gravitational acceleration, m/s^2, along world ``-z``.
        package_dirs: Extra folders for ``package://`` URIs (exochain's and example-robot-data's
            are always searched).
        **params: Values of the model file's xacro arguments, by the paper's symbols for the
            builtin models (``m0 m1 m2 l1 l2 J c_x c_y c_phi k0 k1 k2 k_x k_y k_phi``, segment
            options ``com1 com2 gyr1 gyr2 gyr_long``, ``link_damping="absolute"|"relative"``;
            the exoskeleton models' ``m_exo1 m_exo2 com_exo1 com_exo2 gyr_exo1 gyr_exo2
            k_exo1 k_exo2``, straps ``c_strap1 c_strap2 d_strap1 d_strap2``,
            ``attach="joints"|"rigid"``).

    Returns:
        The `Chain`.

    Raises:
        ModelError: A missing file, malformed XML, an unknown builtin name, a non-physical value.
        ParameterError: A parameter the model file does not declare, or a bad value.
    """
    if not (isinstance(g, int | float) and math.isfinite(g) and g >= 0):
        raise ParameterError(f"g={g!r}: accepted: a finite number >= 0 (m/s^2)")
    text, label, used = urdf_text(source, params)
    return build_chain(text, source=label, params=used, g=g, package_dirs=package_dirs)


def builtin_path(name: str) -> Path:
    """Return the xacro source of a builtin model."""
    if name not in _resources.BUILTIN_MODELS:
        raise ModelError(
            f"unknown builtin model {name!r}; accepted: {', '.join(_resources.BUILTIN_MODELS)}, "
            "a .urdf or .urdf.xacro path, or a URDF string"
        )
    return _resources.urdf_dir() / f"{name}.urdf.xacro"


def urdf_text(source: str | Path, params: dict[str, object]) -> tuple[str, str, dict[str, str]]:
    """Return a model source's URDF text, its label and its parameters with their defaults."""
    if isinstance(source, str) and source.lstrip().startswith("<"):
        _no_params(params, "a URDF string")
        return source, "<string>", {}
    if isinstance(source, str) and source in _resources.BUILTIN_MODELS:
        check_parameters(params)
        path = builtin_path(source)
        return _render(path, params), source, _with_defaults(path, params)
    path = Path(source)
    if not path.is_file():
        if isinstance(source, str) and "/" not in source and "." not in source:
            builtin_path(source)  # raises: an unknown builtin name
        raise ModelError(f"model file {str(path)!r} not found")
    if path.name.endswith(".xacro"):
        return _render(path, params), str(path), _with_defaults(path, params)
    _no_params(params, f"{path.name} (a plain URDF; use a .urdf.xacro for parameters)")
    return path.read_text(encoding="utf-8"), str(path), {}


def _render(path: Path, params: dict[str, object]) -> str:
    return _xacro.render(path, params)


def _with_defaults(path: Path, params: dict[str, object]) -> dict[str, str]:
    values = _xacro.declared_args(path)
    values.update({k: _xacro.format_value(v) for k, v in params.items()})
    return values


def _no_params(params: dict[str, object], what: str) -> None:
    if params:
        name = sorted(params)[0]
        raise ParameterError(f"unknown parameter {name!r}: {what} takes none")


def check_parameters(params: dict[str, object]) -> None:
    """Check values of the builtin models' xacro arguments (and of the limb mount's base).

    Raises:
        ModelError: A mass, length, spring or damper out of its physical range.
        ParameterError: A value that is not a number, or not one of a choice's options.
    """
    for name, value in params.items():
        if name in _POSITIVE + _NON_NEGATIVE + _FRACTIONS:
            number = _number(name, value)
            if name in _POSITIVE and not number > 0:
                raise ModelError(f"{name}={value!r}: accepted: a finite number > 0")
            if name in _NON_NEGATIVE and not number >= 0:
                raise ModelError(f"{name}={value!r}: accepted: a finite number >= 0")
            if name in _FRACTIONS and not 0 <= number <= 1:
                raise ModelError(f"{name}={value!r}: accepted: a fraction in [0, 1]")
    for name, choices in _CHOICES.items():
        if name in params and params[name] not in choices:
            accepted = ", ".join(repr(c) for c in choices)
            raise ParameterError(f"{name}={params[name]!r}: accepted: {accepted}")


def _number(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ParameterError(f"{name}={value!r}: accepted: a number")
    number = float(value)
    if not math.isfinite(number):
        raise ModelError(f"{name}={value!r}: accepted: a finite number")
    return number


def build_chain(
    urdf: str,
    *,
    source: str = "<string>",
    params: dict[str, str] | None = None,
    g: float = 9.81,
    package_dirs: tuple[str | Path, ...] = (),
) -> Chain:
    """Build a `Chain` from URDF text (see `load_model`)."""
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as exc:
        raise ModelError(f"malformed URDF XML in {source}: {exc}") from None
    if root.tag != "robot":
        raise ModelError(f"{source}: root element is <{root.tag}>; accepted: <robot>")
    try:
        model = pin.buildModelFromXML(urdf)
    except (RuntimeError, ValueError) as exc:
        raise ModelError(f"Pinocchio cannot read {source}: {_first_line(exc)}") from None
    model.gravity = pin.Motion(np.array([0.0, 0.0, -g]), np.zeros(3))
    _check_inertias(model, source)
    try:
        visual = pin.buildGeomFromUrdfString(
            model, urdf, pin.GeometryType.VISUAL, package_dirs=_resources.package_dirs(package_dirs)
        )
    except (RuntimeError, ValueError) as exc:
        raise ModelError(
            f"cannot load the visual geometry of {source}: {_first_line(exc)}"
        ) from None
    passive, exoskeleton = parse_extensions(urdf, model)
    return Chain(
        name=model.name,
        model=model,
        visual_model=visual,
        passive=passive,
        urdf=urdf,
        params=dict(params or {}),
        source=source,
        exoskeleton=exoskeleton,
    )


def _check_inertias(model: pin.Model, source: str) -> None:
    for joint in range(1, model.njoints):
        inertia = model.inertias[joint]
        body = model.names[joint]
        if not (inertia.mass >= 0 and np.isfinite(inertia.mass)):
            raise ModelError(
                f"{source}: body of joint {body!r} has mass {inertia.mass}; accepted: >= 0"
            )
        eig = np.linalg.eigvalsh(inertia.inertia)
        scale = max(1.0, float(np.max(np.abs(eig))))
        if eig[0] < -1e-12 * scale or eig[2] > eig[0] + eig[1] + 1e-12 * scale:
            raise ModelError(
                f"{source}: body of joint {body!r} has a non-physical inertia, principal moments "
                f"{np.round(eig, 9).tolist()}; accepted: >= 0 and each <= the sum of the others"
            )


def _first_line(exc: BaseException) -> str:
    """Return the informative line of a C++ exception (coal prefixes file/function/line)."""
    lines = [line.strip() for line in str(exc).strip().splitlines() if line.strip()]
    for line in lines:
        if line.startswith("message:"):
            return line.removeprefix("message:").strip()
    return lines[0] if lines else type(exc).__name__
