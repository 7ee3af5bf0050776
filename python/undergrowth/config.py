"""Configuration: ``ug.Config``, generated from the C++ field table.

Every parameter, its default, unit, bounds and meaning is declared once, in
``cpp/undergrowth/core/config.hpp``. This module builds pydantic models from that table, so
Python, YAML files and ``undergrowth dump-config`` can never disagree with the C++ core.

    cfg = ug.Config()                      # RAVON defaults
    cfg.vehicle.height = 2.2               # checked on assignment
    cfg = ug.Config.from_yaml("robot.yaml")
    cfg.to_yaml("robot.yaml")

A wrong key, type or value raises :class:`ConfigError` naming the dotted key.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import tempfile
from pathlib import Path
from typing import Any, ClassVar

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model

from undergrowth import _core

__all__ = ["Config", "ConfigError", "schema"]

_TYPES = {"float": float, "int": int, "bool": bool}
_PRESETS = Path(__file__).resolve().parent / "presets"


#: Flow collections ([...] and {...}) nested deeper than this are refused before parsing: no
#: configuration or scenario needs more than a few levels, and PyYAML's recursive parser takes
#: seconds over a few thousand of them before it fails.
MAX_YAML_NESTING = 64


def _flow_nesting(text: str) -> int:
    """The deepest nesting of [ and { in the text (brackets in quoted strings count too)."""
    depth = peak = 0
    for ch in re.sub(r"[^\[\]{}]+", "", text):
        depth = depth + 1 if ch in "[{" else max(0, depth - 1)
        peak = max(peak, depth)
    return peak


def parse_yaml(text: str, where: str, error: type[Exception]) -> Any:
    """``yaml.safe_load(text)``; malformed YAML, or YAML nested deeper than MAX_YAML_NESTING
    flow levels or than the parser's recursion allows, raises ``error`` naming ``where``."""
    if _flow_nesting(text) > MAX_YAML_NESTING:
        raise error(
            f"{where}: not valid YAML: nested too deeply (more than {MAX_YAML_NESTING} "
            "levels of [ or {)"
        )
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise error(f"{where}: not valid YAML: {e}") from None
    except RecursionError:
        raise error(f"{where}: not valid YAML: nested too deeply") from None


class ConfigError(ValueError):
    """A configuration key is unknown, or its value has the wrong type or is out of range."""


def schema() -> list[dict[str, Any]]:
    """Every field: section, key, type, default, bounds (lo, hi, lo_open, hi_open), unit, doc."""
    return [dict(f) for f in _core.CoreConfig.schema()]


def _field(entry: dict[str, Any]) -> tuple[type, Any]:
    kind = _TYPES[entry["type"]]
    bounds: dict[str, Any] = {}
    if kind is not bool:
        if math.isfinite(entry["lo"]):
            bounds["gt" if entry["lo_open"] else "ge"] = entry["lo"]
        if math.isfinite(entry["hi"]):
            bounds["lt" if entry["hi_open"] else "le"] = entry["hi"]
    if kind is float:
        bounds["allow_inf_nan"] = False
    unit = f"[{entry['unit']}] " if entry["unit"] else ""
    return kind, Field(entry["default"], strict=True, description=unit + entry["doc"], **bounds)


def _describe(err: ValidationError, prefix: str, known: list[str]) -> str:
    """One line per problem: 'vehicle.height: Input should be greater than 0 (got -1)'."""
    lines = []
    for e in err.errors():
        key = ".".join([prefix, *(str(p) for p in e["loc"])]).strip(".")
        if e["type"] == "extra_forbidden":
            name = str(e["loc"][-1])
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else f"; known keys: {', '.join(known)}"
            lines.append(f"{key}: unknown key{hint}")
            continue
        got = e.get("input")
        msg = e["msg"]
        if isinstance(got, str):
            try:
                float(got)
                msg += " (a number was written as text; YAML reads 1e-3 as text, write 1.0e-3)"
            except ValueError:
                pass
        lines.append(f"{key}: {msg} (got {got!r})")
    return "\n".join(lines)


class _Section(BaseModel):
    """Base of the generated section models: unknown keys and bad values raise ConfigError."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True)
    _section_name: ClassVar[str] = ""

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in type(self).model_fields:
            known = list(type(self).model_fields)
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise ConfigError(f"{self._section_name}.{name}: unknown key{hint}")
        try:
            super().__setattr__(name, value)
        except ValidationError as e:
            known = list(type(self).model_fields)
            raise ConfigError(_describe(e, self._section_name, known)) from None


def _build_sections() -> dict[str, type[_Section]]:
    fields: dict[str, dict[str, tuple[type, Any]]] = {}
    for entry in schema():
        fields.setdefault(entry["section"], {})[entry["key"]] = _field(entry)
    models = {}
    for section, spec in fields.items():
        model = create_model(f"{section.capitalize()}Config", __base__=_Section, **spec)
        model._section_name = section
        model.__doc__ = f"The '{section}' section of the configuration."
        models[section] = model
    return models


_SECTIONS = _build_sections()


class Config:
    """All parameters of undergrowth, in sections (``vehicle``, ``mount``, ``scan``, ...).

    The defaults are RAVON's (paper Sec. III-V). Fields are attributes of the sections:
    ``cfg.vehicle.climb_limit_deg``. Angles are in degrees, lengths in metres.
    """

    def __init__(self, **sections: Any) -> None:
        unknown = [s for s in sections if s not in _SECTIONS]
        if unknown:
            close = difflib.get_close_matches(unknown[0], list(_SECTIONS), n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise ConfigError(
                f"{unknown[0]}: unknown section{hint} (sections: {', '.join(_SECTIONS)})"
            )
        for name, model in _SECTIONS.items():
            value = sections.get(name, {})
            if isinstance(value, model):
                obj = value.model_copy(deep=True)
            elif isinstance(value, dict):
                try:
                    obj = model.model_validate(value)
                except ValidationError as e:
                    raise ConfigError(_describe(e, name, list(model.model_fields))) from None
            else:
                raise ConfigError(f"{name}: expected a mapping of keys to values, got {value!r}")
            object.__setattr__(self, name, obj)
        self.validate()

    def __setattr__(self, name: str, value: Any) -> None:
        raise ConfigError(f"{name}: set fields of a section (cfg.{name}.<key> = ...) instead")

    def __getattr__(self, name: str) -> Any:  # only called for missing attributes
        if name.startswith("__"):
            raise AttributeError(name)
        close = difflib.get_close_matches(name, list(_SECTIONS), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise AttributeError(f"Config has no section '{name}'{hint}")

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Config) and self.to_dict() == other.to_dict()

    def __repr__(self) -> str:
        return f"Config({self.to_dict()!r})"

    # ---- conversions ------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: dict[str, Any] | None) -> Config:
        """A configuration from nested mappings; missing keys keep their defaults."""
        if data is None:
            return cls()
        if not isinstance(data, dict):
            raise ConfigError(f"configuration: expected a mapping of sections, got {data!r:.80}")
        for name, section in data.items():
            if not isinstance(name, str):
                raise ConfigError(f"{name!r}: a section name must be text")
            if isinstance(section, dict) and not all(isinstance(k, str) for k in section):
                raise ConfigError(f"{name}: every key must be text, got {list(section)!r:.80}")
        return cls(**data)

    def to_dict(self) -> dict[str, dict[str, Any]]:
        return {name: getattr(self, name).model_dump() for name in _SECTIONS}

    def copy(self) -> Config:
        return Config.from_dict(self.to_dict())

    @classmethod
    def from_yaml(cls, path: str | os.PathLike[str]) -> Config:
        """Loads a YAML file. Unknown keys or bad values raise ConfigError naming the key."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as e:
            raise ConfigError(f"{p}: cannot read configuration file ({e.strerror})") from None
        except UnicodeDecodeError as e:
            raise ConfigError(f"{p}: not a YAML text file (not UTF-8 at byte {e.start})") from None
        data = parse_yaml(text, str(p), ConfigError)
        try:
            return cls.from_dict(data)
        except ConfigError as e:
            raise ConfigError(f"{p}: {e}") from None

    @classmethod
    def preset(cls, name: str) -> Config:
        """A built-in configuration for a known robot: see ``Config.presets()``."""
        p = _PRESETS / f"{name}.yaml"
        if not p.is_file():
            raise ConfigError(f"preset '{name}': unknown; presets: {', '.join(cls.presets())}")
        return cls.from_yaml(p)

    @staticmethod
    def presets() -> list[str]:
        """Names of the built-in presets (ravon, kitti, rellis)."""
        return sorted(p.stem for p in _PRESETS.glob("*.yaml"))

    def to_yaml_text(self) -> str:
        """YAML with every key commented with its unit and meaning."""
        docs = {(e["section"], e["key"]): e for e in schema()}
        out = [
            "# undergrowth configuration. Defaults: RAVON (paper Sec. III-V).",
            "# Lengths in metres, angles in degrees, speeds in m/s.",
        ]
        for name, values in self.to_dict().items():
            out.append(f"{name}:")
            for key, value in values.items():
                entry = docs[(name, key)]
                unit = f"[{entry['unit']}] " if entry["unit"] else ""
                out.append(f"  {key}: {_yaml_scalar(value)}  # {unit}{entry['doc']}")
        return "\n".join(out) + "\n"

    def to_yaml(self, path: str | os.PathLike[str]) -> None:
        """Writes the YAML atomically: a reader never sees a half-written file."""
        atomic_write_text(Path(path), self.to_yaml_text())

    # ---- checks and the C++ side ------------------------------------------------------------

    def validate(self) -> None:
        """Checks the relations between fields (the C++ core's rules); raises ConfigError."""
        errors = self._core_config().validate()
        if errors:
            raise ConfigError("\n".join(errors))

    def _core_config(self) -> _core.CoreConfig:
        core = _core.CoreConfig()
        for name, values in self.to_dict().items():
            for key, value in values.items():
                core.set(name, key, value)
        return core

    def to_core(self) -> _core.CoreConfig:
        """The equivalent C++ configuration; raises ConfigError if it is invalid."""
        self.validate()
        return self._core_config()


def _yaml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = repr(value)
        if "e" in text and "." not in text:  # YAML 1.1 needs a dot in 1.0e-05
            mantissa, exponent = text.split("e")
            text = f"{mantissa}.0e{exponent}"
        return text
    return str(value)


def atomic_write_text(path: Path, text: str) -> None:
    """Writes text to path through a temporary file in the same folder and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
