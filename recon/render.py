"""Pictures of results, headless: renderers behind one seam.

A renderer is any object with a ``name`` and one method::

    render(result: dict, path: Path, *, every: float = 0.5) -> Path

that draws from a result's data (the ``result.json`` dict, never pymunk objects) into ``path``
(its suffix names the format: png, svg, pdf; a renderer may support gif). ``RENDERERS`` holds
the built-in ones (``trajectories``, ``impact``, ``timeline``); other packages add theirs under
the entry-point group ``recon.renderers``. The drawing functions in
:mod:`recon.presentation.pictures.draw` take a matplotlib ``Axes``, so users can put recon's
drawings in figures of their own.

The built-in renderers (:mod:`recon.presentation.pictures.renderers`) are named here by module
path and loaded when first used, as an entry point is: this seam imports nothing above the
foundation, so a result can be saved with pictures through it (:meth:`recon.result.record.Result.save`)
without the result layer importing the presentation.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

from recon.plumbing.plugins import Registry, lazy_attributes

__all__ = ["Renderer", "RENDERERS", "get_renderer", "TrajectoryRenderer", "ImpactRenderer", "TimelineRenderer",
           "EdrRenderer", "save_figure"]

FORMATS = ("png", "svg", "pdf")


@runtime_checkable
class Renderer(Protocol):
    """The seam: draw a result into a file."""

    name: str

    def render(self, result: dict, path: Path, *, every: float = 0.5) -> Path:
        """Draw ``result`` into ``path``; return the path written."""
        ...


def save_figure(fig, path: Path) -> Path:  # type: ignore[no-untyped-def]
    """Write a Figure to ``path`` (format from the suffix) through a temporary file: whole or nothing."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise ValueError(f"unknown picture format '{fmt}'; known: {', '.join(FORMATS)}")
    from recon.plumbing.output_files import atomic_write

    FigureCanvasAgg(fig)
    # zlib level 3 instead of 6: a third of the encoding time for files about 10 % larger
    options = {"pil_kwargs": {"compress_level": 3}} if fmt == "png" else {}
    return atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, **options))


#: the built-in renderers, by module path: loaded on first use (:func:`recon.plumbing.plugins.load`)
BUILT_IN = {
    "TrajectoryRenderer": "recon.presentation.pictures.renderers:TrajectoryRenderer",
    "ImpactRenderer": "recon.presentation.pictures.renderers:ImpactRenderer",
    "TimelineRenderer": "recon.presentation.pictures.renderers:TimelineRenderer",
    "EdrRenderer": "recon.presentation.pictures.renderers:EdrRenderer",
}
__getattr__ = lazy_attributes(__name__, BUILT_IN)  # the renderer classes load when first used


RENDERERS: Registry[Renderer] = Registry("renderer", "recon.renderers")
RENDERERS.register("trajectories", BUILT_IN["TrajectoryRenderer"],
                   "The plan of the run to scale (the paper's Figs. 5-6); ``.gif`` animates the whole run.")
RENDERERS.register("impact", BUILT_IN["ImpactRenderer"],
                   "Each impact as small multiples of its instants (the paper's Fig. 7); every impact, or one.")
RENDERERS.register("timeline", BUILT_IN["TimelineRenderer"],
                   "The time-distance diagram of every vehicle with its events (and its speeds).")
RENDERERS.register("edr", BUILT_IN["EdrRenderer"],
                   "Each event data recorder of the scene's evidence against the run's simulated recorder.")


def get_renderer(renderer: str | Renderer) -> Renderer:
    """A renderer by registered name, or an object used as it is."""
    if isinstance(renderer, str):
        return RENDERERS.factory(renderer)()
    if not isinstance(renderer, Renderer):
        raise TypeError(f"renderer {renderer!r} has no name/render; see recon.render.Renderer")
    return renderer
