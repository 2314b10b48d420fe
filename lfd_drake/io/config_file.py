"""Experiment parameters as typed dataclasses read from ``diagrams/*.yaml``.

Unknown keys, missing keys and values of the wrong type are reported with their dotted path
(``therapist.stiffness``), so a typo in a YAML file never passes silently. A key given twice
in one mapping is refused (YAML would keep the last silently), and aliases may not expand a
small file into a huge one. Values are then checked against their physical bounds
(:mod:`lfd_drake.experiments.bounds`).
"""

from __future__ import annotations

import dataclasses
import difflib
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import yaml

from lfd_drake.io.demonstrations import is_number

T = TypeVar("T")
MAX_FILE_BYTES = 1_000_000  # an experiment file is a few kB
MAX_NODES = 100_000  # values after alias expansion


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """Safe YAML that refuses duplicate keys, parsed by libyaml (C) when PyYAML has it: a
    file of 10 000 list entries parses in a fraction of a second instead of about four."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, str | int | float | bool) and key in seen:
                raise ConfigError(
                    f"line {key_node.start_mark.line + 1}: key {short(key)} appears twice in one "
                    f"mapping (first on line {seen[key] + 1}); remove one"
                )
            if isinstance(key, str | int | float | bool):
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def short(value: Any, limit: int = 60) -> str:
    """``repr`` for a message: numpy scalars as plain numbers, long values cut."""
    if hasattr(value, "item") and getattr(value, "ndim", None) == 0:
        value = value.item()
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 5] + " …" + text[-3:]


def _expanded_size(node, sizes: dict) -> int:
    """How many values the composed YAML ``node`` stands for once aliases are expanded."""
    if id(node) in sizes:
        return sizes[id(node)]
    sizes[id(node)] = 1  # a recursive alias counts once here; the size check still bounds it
    if isinstance(node, yaml.SequenceNode):
        size = 1 + sum(_expanded_size(child, sizes) for child in node.value)
    elif isinstance(node, yaml.MappingNode):
        size = 1 + sum(_expanded_size(k, sizes) + _expanded_size(v, sizes) for k, v in node.value)
    else:
        size = 1
    sizes[id(node)] = min(size, MAX_NODES + 1)
    return sizes[id(node)]


class ConfigError(ValueError):
    """A YAML experiment file that does not fit its dataclass."""


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read an experiment file (a path or a shipped experiment's name), with clear errors."""
    try:
        from lfd_drake.station.resources import experiment_file  # the station imports this module

        path = experiment_file(path)
    except FileNotFoundError as error:
        raise ConfigError(str(error)) from None
    if not path.is_file():
        raise ConfigError(f"{path}: no such file")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise ConfigError(
            f"{path}: {path.stat().st_size} bytes; an experiment file is at most "
            f"{MAX_FILE_BYTES} bytes"
        )
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(f"{path}: not a UTF-8 text file ({error.reason})") from None
    try:
        data = _load(text, path)
    except ConfigError as error:
        raise ConfigError(f"{path}: {error}") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {short(str(error), 300)}") from None
    except RecursionError:
        raise ConfigError(f"{path}: nested too deeply (or a recursive alias)") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level")
    robot = data.get("robot")
    if (
        isinstance(robot, dict)
        and isinstance(robot.get("model"), str)
        and "://" not in robot["model"]
    ):
        robot["model"] = str(path.resolve().parent / robot["model"])  # relative to the file
    return data


def _load(text: str, path: Path) -> Any:
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_size(node, {}) > MAX_NODES:
            raise ConfigError(
                f"its aliases (*name) expand to more than {MAX_NODES} values; write the "
                "values out or use fewer aliases"
            )
        return loader.construct_document(node)
    finally:
        loader.dispose()


def from_mapping(cls: type[T], data: Any, where: str = "") -> T:
    """Build dataclass ``cls`` from a nested mapping, checking keys and types."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where or cls.__name__}: expected a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        moved = getattr(cls, "MOVED_KEYS", {}).get(unknown[0])
        if moved is not None:
            raise ConfigError(
                f"{_join(where, unknown[0])}: now {_join(where, moved)} (Drake's config blocks)"
            )
        raise ConfigError(
            f"{_join(where, unknown[0])}: unknown key (expected one of {sorted(fields)})"
        )
    values = {}
    for name, field in fields.items():
        key = _join(where, name)
        if name not in data:
            if (
                field.default is dataclasses.MISSING
                and field.default_factory is dataclasses.MISSING
            ):
                raise ConfigError(f"{key}: missing")
            continue
        if is_drake_struct(hints[name]):
            default = field.default_factory() if callable(field.default_factory) else None
            values[name] = _drake_struct(hints[name], data[name], key, default)
        else:
            values[name] = _convert(hints[name], data[name], key)
    try:
        built = cls(**values)
    except (ValueError, TypeError, ZeroDivisionError) as error:
        raise ConfigError(f"{where or cls.__name__}: {error}") from None
    if not where and "experiment" in fields:  # a whole experiment: bounds, unique names
        from lfd_drake.experiments.bounds import check_bounds

        try:
            check_bounds(built)
        except ValueError as error:
            raise ConfigError(str(error)) from None
    return built


def is_drake_struct(hint: Any) -> bool:
    """A Drake config struct (``SimulatorConfig``, ``MultibodyPlantConfig``): its bound schema
    lists its fields."""
    return (
        isinstance(hint, type)
        and hint.__module__.startswith("pydrake")
        and hasattr(hint, "__fields__")
    )


def drake_config_fields(config) -> dict:
    """A Drake config struct as a mapping of its fields, as its YAML block spells it."""
    return {f.name: getattr(config, f.name) for f in type(config).__fields__}


def drake_config_copy(config):
    """A new Drake config struct with ``config``'s values, nested structs copied too (the
    structs are mutable)."""
    copy = type(config)()
    for name, value in drake_config_fields(config).items():
        setattr(copy, name, drake_config_copy(value) if is_drake_struct(type(value)) else value)
    return copy


def drake_config_plain(config) -> dict:
    """A Drake config struct as plain data (nested structs as mappings, arrays as lists), as
    its YAML block spells it: for ``result.json`` and for comparing configurations."""

    def plain(value):
        if is_drake_struct(type(value)):
            return drake_config_plain(value)
        return value.tolist() if hasattr(value, "tolist") else value

    return {name: plain(value) for name, value in drake_config_fields(config).items()}


def _drake_struct(schema: type, data: Any, where: str, default=None):
    """A Drake config struct from its YAML block, checked field by field against Drake's
    schema; fields the block leaves out keep ``default``'s values (Drake's without one)."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"{where}: expected a mapping (Drake's {schema.__name__}), got {short(data)}"
        )
    types_ = {f.name: f.type for f in schema.__fields__}
    unknown = sorted(set(data) - set(types_))
    if unknown:
        close = difflib.get_close_matches(unknown[0], types_, n=1)
        hint = f"did you mean {close[0]!r}?" if close else f"its keys: {', '.join(sorted(types_))}"
        raise ConfigError(
            f"{_join(where, unknown[0])}: not a key of Drake's {schema.__name__} ({hint})"
        )
    built = schema() if default is None else drake_config_copy(default)
    for name, value in data.items():
        key, hint = _join(where, name), types_[name]
        if is_drake_struct(hint):  # a nested struct (an Rgba colour: {rgba: [r, g, b, a]})
            value = _drake_struct(hint, value, key, getattr(built, name))
        else:
            value = _convert(hint, value, key)
        try:
            setattr(built, name, value)
        except (ValueError, TypeError, RuntimeError) as error:  # Drake's own check of it
            raise ConfigError(f"{key}: {error}") from None
    return built


def _join(where: str, name: str) -> str:
    return f"{where}.{name}" if where else name


def _convert(hint: Any, value: Any, where: str) -> Any:
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if dataclasses.is_dataclass(hint):
        return from_mapping(hint, value, where)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        (inner,) = [a for a in args if a is not type(None)]
        return _convert(inner, value, where)
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{where}: expected a list, got {short(value)}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"{where}: expected {len(args)} values, got {len(value)}")
        return tuple(
            _convert(a, v, f"{where}[{i}]")
            for i, (a, v) in enumerate(zip(args, value, strict=True))
        )
    if origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping, got {short(value)}")
        return {str(k): _convert(args[1], v, _join(where, str(k))) for k, v in value.items()}
    if hint is float:
        if isinstance(value, str) and is_number(value):
            raise ConfigError(
                f"{where}: expected a number, got the text {short(value)} (YAML reads a number "
                "in exponent notation without a decimal point as text: write it like 1.0e-3)"
            )
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{where}: expected a number, got {short(value)}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: expected an integer, got {short(value)}")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {short(value)}")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {short(value)}")
        return value
    if hint is np.ndarray:  # a Drake struct's vector field
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{where}: expected a list of numbers, got {short(value)}")
        return np.array([_convert(float, v, f"{where}[{i}]") for i, v in enumerate(value)])
    raise TypeError(f"{where}: unsupported field type {hint!r}")
