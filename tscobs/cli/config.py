"""The ``--config`` option: a YAML file of settings read into a command's defaults.

Every key is checked against :data:`CONFIG_KEYS` and the option it sets (a whole
number, a path, a name) before the command runs, so a bad file is one line and exit
2; a flag given on the command line still wins over the file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

__all__ = ["CONFIG_KEYS", "config_option"]


CONFIG_KEYS = {
    "problem": "problem_name",
    "options": "options",
    "controlled": "controlled",
    "variant": "variant",
    "policies": "n_policies",
    "rollouts": "n_rollouts",
    "seed": "seed",
    "tail": "tail",
    "alpha": "alpha",
    "test": "test",
    "correction": "correction",
    "design": "design",
    "look_every": "look_every",
    "start": "starts",
    "strategy": "strategy",
    "batch_size": "batch_size",
    "executor": "executor",
    "workers": "workers",
    "db": "db",
    "objective": "objective",
    "costs": "costs_path",
    "margin": "margin",
    "cut": "cut",
}
"""Config-file keys -> the command's parameters."""


def _load_config(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    """Read a YAML config into the command's defaults: flags given still win."""
    if value is None:
        return
    data = _read_config(ctx, param, value)
    ctx.meta["config_path"] = value  # an input no output may overwrite
    names = {p.name for p in ctx.command.params}
    defaults: dict[str, Any] = {}
    for key, item in data.items():
        target = CONFIG_KEYS.get(str(key))
        if target is None:
            raise click.BadParameter(
                f"unknown setting {key!r} in {value!r}; valid: "
                f"{', '.join(sorted(CONFIG_KEYS))}",
                ctx,
                param,
            )
        if target not in names:
            # A study's file serves every command: each takes the settings it has.
            continue
        if target == "options":
            if not isinstance(item, dict):
                raise click.BadParameter(
                    f"'options' in {value!r} must be a mapping", ctx, param
                )
            # Merged with -o flags in setup_problem (a flag wins for its own key).
            ctx.meta["config_options"] = tuple(f"{k}={v}" for k, v in item.items())
            continue
        defaults[target] = _config_value(ctx, param, (value, key, target), item)
    ctx.default_map = {**(ctx.default_map or {}), **defaults}


def _read_config(
    ctx: click.Context, param: click.Parameter, value: str
) -> dict[Any, Any]:
    """The mapping a YAML config file holds, or one clear refusal."""
    import yaml

    path = Path(value)
    if not path.is_file():
        raise click.BadParameter(f"{value!r} does not exist", ctx, param)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except (UnicodeDecodeError, ValueError):
        raise click.BadParameter(
            f"{value!r} is not a text (YAML) file", ctx, param
        ) from None
    except OSError as error:
        raise click.BadParameter(
            f"cannot read {value!r}: {error.strerror}", ctx, param
        ) from None
    except yaml.YAMLError as error:
        first = str(error).strip().splitlines()[0]
        raise click.BadParameter(
            f"{value!r} is not valid YAML: {first}", ctx, param
        ) from None
    if not isinstance(data, dict):
        raise click.BadParameter(
            f"{value!r} must hold a mapping of settings", ctx, param
        )
    return data


def _config_value(
    ctx: click.Context, param: click.Parameter, where: tuple[str, Any, str], item: Any
) -> Any:
    """One config setting checked against its option's type, as the option takes it.

    ``where`` is (the file, the setting's key, the command's parameter it sets).
    """
    value, key, target = where
    kind = next(p.type for p in ctx.command.params if p.name == target)
    if isinstance(kind, click.types.IntParamType) and (
        isinstance(item, bool)
        or not isinstance(item, (int, str))
        or (isinstance(item, str) and not item.strip().lstrip("-").isdigit())
    ):
        raise click.BadParameter(
            f"{key!r} in {value!r} must be a whole number, got {item!r}", ctx, param
        )
    if (
        isinstance(kind, click.Path)
        or target in ("problem_name", "variant", "controlled")
    ) and not isinstance(item, (str, list) if target == "controlled" else str):
        # A path or a name: yaml's numbers, booleans and lists are not one.
        what = "a path" if isinstance(kind, click.Path) else "a name"
        raise click.BadParameter(
            f"{key!r} in {value!r} must be {what}, got {item!r}", ctx, param
        )
    if target == "starts":
        return tuple(item) if isinstance(item, list) else (str(item),)
    if target == "controlled" and isinstance(item, list):
        return ",".join(str(i) for i in item)
    return item


config_option = click.option(
    "--config",
    type=click.Path(dir_okay=False),
    callback=_load_config,
    is_eager=True,
    expose_value=False,
    help="A YAML file of settings (see configs/); flags given here override it.",
)
