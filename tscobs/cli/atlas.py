"""``tscobs atlas``: the maps the prior ranks by (:mod:`~tscobs.validity.atlas`)."""

from __future__ import annotations

import click

__all__ = ["atlas_group"]


@click.group("atlas")
def atlas_group() -> None:
    """The atlas: what each learner reached with every mask on the maps trained.

    `search --scorer prior` ranks a new map's masks by it. The shipped atlas holds
    the maps judged in docs/validity.md; build your own from your complete studies
    (`tscobs validate`'s run folders) and give it with --atlas.
    """


@atlas_group.command("build")
@click.option(
    "--study",
    "studies",
    multiple=True,
    type=click.Path(file_okay=False),
    help="A complete study folder: every non-empty mask of the RESCO groups trained "
    "100 episodes on each seed, per learner (repeatable) [default: the shipped "
    "atlas's, runs/validity/ingolstadt7, cologne8 and grid4x4].",
)
@click.option(
    "--out",
    type=click.Path(dir_okay=False),
    help="Write the atlas here [default: print it].",
)
def atlas_build_command(studies: tuple[str, ...], out: str | None) -> None:
    """Build an atlas from complete studies; the same logs give the same bytes.

    Example: tscobs atlas build --study runs/validity/ingolstadt7 --study
    runs/validity/cologne8 --study my-study --out my-atlas.json ; tscobs search
    mynet --scorer prior --algo dqn --atlas my-atlas.json
    """
    from pathlib import Path

    from tscobs.cli.common import check_output
    from tscobs.outputs import Outputs, refuse_overwrite
    from tscobs.validity.atlas import ATLAS_STUDIES, build_atlas

    roots = [Path(s) for s in studies] or [
        Path("runs/validity") / name for name in ATLAS_STUDIES
    ]
    check_output(out)
    flag = "--study" if studies else "the shipped atlas's study"
    refuse_overwrite(
        {"--out": out},
        None,
        {
            flag + (f" ({i + 1})" if len(roots) > 1 else ""): r
            for i, r in enumerate(roots)
        },
    )
    text = build_atlas(roots).to_json()
    if out is None:
        click.echo(text, nl=False)
        return
    with Outputs() as outputs:
        outputs.temp(out).write_text(text)
    click.echo(f"wrote {out}: {len(roots)} studies", err=True)
