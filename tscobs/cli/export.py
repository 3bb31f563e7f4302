"""The ``export`` command: the result store's rollouts and searches as tables."""

from __future__ import annotations

from pathlib import Path

import click

from tscobs.errors import MissingExtraError, OutputError, StoreError
from tscobs.outputs import Outputs


@click.command("export")
@click.option(
    "--db",
    type=click.Path(dir_okay=False),
    help="The result store [default: $TSCOBS_DB, else the only store in "
    "~/.cache/tscobs].",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["csv", "parquet"]),
    default="csv",
    show_default=True,
    help="The table format (parquet needs pyarrow).",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default=".",
    show_default=True,
    help="The folder for rollouts.EXT and searches.EXT.",
)
def export_command(db: str | None, fmt: str, out_dir: str) -> None:
    """Write the store's rollouts and searches as tables (CSV or Parquet)."""
    from tscobs.store import Store

    path = _store_path(db)
    if fmt == "parquet":
        import importlib.util

        if importlib.util.find_spec("pyarrow") is None:
            raise MissingExtraError("Parquet export needs pyarrow: pip install pyarrow")
    folder = Path(out_dir)
    if not folder.is_dir():
        raise OutputError(f"folder {out_dir!r} does not exist")
    from tscobs.outputs import refuse_overwrite

    refuse_overwrite(
        {
            f"--out ({name}.{fmt})": folder / f"{name}.{fmt}"
            for name in ("rollouts", "searches")
        },
        {"the result store (--db)": path},
    )
    with Store(path, readonly=True) as store:
        tables = store.tables()
    try:
        with Outputs() as out:
            for name, frame in tables.items():
                target = out.temp(folder / f"{name}.{fmt}")
                if fmt == "csv":
                    frame.to_csv(target, index=False)
                else:
                    frame.to_parquet(target, index=False)
    except OSError as error:
        first = (str(error).strip().splitlines() or ["write failed"])[0]
        raise OutputError(
            f"cannot write the tables to {str(folder)!r} ({first}); is the disk "
            "full? Nothing was written"
        ) from None
    for name, frame in tables.items():
        click.echo(f"{folder / f'{name}.{fmt}'}: {len(frame)} rows")


def _store_path(db: str | None) -> Path:
    """The store to export: ``--db``, else $TSCOBS_DB, else the only cached one."""
    from tscobs.store import cache_dir, default_path

    path = Path(db) if db else default_path()
    if not db and not path.is_file():
        cache = cache_dir()
        found = sorted(cache.glob("*.sqlite")) if cache.is_dir() else []
        if len(found) == 1:
            path = found[0]
        elif found:
            names = ", ".join(p.name for p in found)
            raise StoreError(
                f"{len(found)} result stores in {str(cache)!r} ({names}): give one "
                "with --db"
            )
    if not path.is_file():
        raise StoreError(f"no result store at {str(path)!r}")
    return path
