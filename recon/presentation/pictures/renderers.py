"""The built-in renderers behind the :mod:`recon.render` seam: the plan, the impact, the timeline, the recorders."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from recon.render import save_figure

__all__ = ["TrajectoryRenderer", "ImpactRenderer", "TimelineRenderer", "EdrRenderer"]


@dataclass(frozen=True)
class TrajectoryRenderer:
    """The plan of the run to scale (the paper's Figs. 5-6); ``.gif`` animates the whole run."""

    name: str = "trajectories"
    units: str = "si"  #: speed unit of its labels (recon.units.OUTPUT_UNITS)
    speed: float = 1.0  #: a GIF's pace: 1 real time, 2 twice as fast

    def render(self, result: dict, path: Path, *, every: float = 0.5) -> Path:
        """Draw the plan (or the animation for a .gif path)."""
        from recon.presentation.pictures.figures import save_animation, trajectories_figure

        path = Path(path)
        if path.suffix.lower() == ".gif":
            from recon.plumbing.output_files import atomic_write

            return atomic_write(path, lambda tmp: save_animation(result, tmp, every=every, speed=self.speed))
        return save_figure(trajectories_figure(result, every=every, units=self.units), path)


@dataclass(frozen=True)
class ImpactRenderer:
    """Each impact as small multiples of its instants (the paper's Fig. 7); every impact, or one."""

    name: str = "impact"
    impact_index: int | None = None  #: None: every impact of the run, a row each
    units: str = "si"  #: speed unit of its colour key (recon.units.OUTPUT_UNITS)

    def render(self, result: dict, path: Path, *, every: float = 0.5) -> Path:
        """Draw the impact's frames."""
        from recon.presentation.pictures.figures import impact_figure

        return save_figure(impact_figure(result, self.impact_index, units=self.units), Path(path))


@dataclass(frozen=True)
class TimelineRenderer:
    """The time-distance diagram of every vehicle with its events (and its speeds)."""

    name: str = "timeline"
    units: str = "si"  #: speed unit of the lower panel (recon.units.OUTPUT_UNITS)

    def render(self, result: dict, path: Path, *, every: float = 0.5) -> Path:
        """Draw the diagram (``every`` is not used)."""
        from recon.presentation.pictures.timeline_plot import timeline_figure

        return save_figure(timeline_figure(result, units=self.units), Path(path))


@dataclass(frozen=True)
class EdrRenderer:
    """Each event data recorder of the scene's evidence against the run's simulated recorder."""

    name: str = "edr"
    units: str = "si"  #: speed unit of its speed and delta-V axes (recon.units.OUTPUT_UNITS)

    def render(self, result: dict, path: Path, *, every: float = 0.5) -> Path:
        """Draw the recorders (``every`` is not used)."""
        from recon.presentation.pictures.edr_plot import edr_figure

        return save_figure(edr_figure(result, units=self.units), Path(path))
